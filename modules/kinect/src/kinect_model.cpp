#include "slam/kinect/kinect_model.hpp"

#include <mrpt/math/CMatrixFixed.h>

namespace slam::kinect {

mrpt::poses::CPose3D KinectModel::optical_in_body() const {
  const mrpt::poses::CPose3D camera(x, y, z, yaw, pitch, roll);
  // Optical axes expressed in the camera body frame: z_opt = x_body,
  // x_opt = -y_body, y_opt = -z_body.
  mrpt::math::CMatrixDouble33 r;
  r(0, 0) = 0; r(0, 1) = 0; r(0, 2) = 1;
  r(1, 0) = -1; r(1, 1) = 0; r(1, 2) = 0;
  r(2, 0) = 0; r(2, 1) = -1; r(2, 2) = 0;
  mrpt::poses::CPose3D optical;
  optical.setRotationMatrix(r);
  return camera + optical;
}

}  // namespace slam::kinect
