#include "refine_stage.hpp"

#include <stdexcept>

#include "json.hpp"

namespace slam::app {

RefineStageResult run_refine_stage(const RefineStageOptions& o, const io::SensorLog& log,
                                   const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry) {
  if (estimate.size() != log.scans.size() || odometry.size() != log.scans.size())
    throw std::logic_error("refine: the estimate and the odometry must hold one pose per scan");
  std::vector<mrpt::poses::CPose2D> odo;
  odo.reserve(odometry.size());
  std::vector<double> stamps;
  for (const auto& p : odometry) odo.push_back(p.pose), stamps.push_back(p.t);
  std::vector<mrpt::poses::CPose2D> poses;
  poses.reserve(estimate.size());
  for (const auto& p : estimate) poses.push_back(p.pose);
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
  pose_graph::RefineStats st;
  const auto refined = pose_graph::refine_trajectory(poses, scans, o.graph, &st, odo, stamps);
  RefineStageResult r;
  r.trajectory.reserve(refined.size());
  for (std::size_t i = 0; i < refined.size(); ++i) r.trajectory.push_back({estimate[i].t, refined[i]});
  r.seconds = st.seconds;
  Json j;
  j.begin_object()
      .field("keyframes", double(st.keyframes))
      .field("sequential_edges", double(st.sequential_edges))
      .field("odometry_edges", double(st.odometry_edges))
      .field("submaps", double(st.submaps))
      .field("loop_closures_tested", double(st.loop_closures_tested))
      .field("loop_closures_accepted", double(st.loop_closures_accepted))
      .field("loop_closures_rejected", double(st.loop_closures_rejected))
      .field("optimizations", double(st.optimizations))
      .field("seconds", st.seconds)
      .field("sequential_s", st.seconds_sequential)
      .field("loops_s", st.seconds_loops)
      .field("optimize_s", st.seconds_optimize)
      .field("non_keyframes_s", st.seconds_non_keyframes)
      .end_object();
  r.summary_json = j.str();
  return r;
}

}  // namespace slam::app
