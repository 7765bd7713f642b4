# The Kinect camera model (depth formula, RGB registration, intrinsics, mount):
# its own small module, so the simulator renders with it and the texture
# pipeline back-projects with it without pulling in PCL.
add_library(slam_kinect src/kinect_model.cpp)
add_library(slam::kinect ALIAS slam_kinect)
target_include_directories(slam_kinect PUBLIC include)
target_link_libraries(slam_kinect PUBLIC mrpt::poses)
slam_warnings(slam_kinect)

slam_test(kinect_model_test SOURCES src/kinect_model_test.cpp LIBS slam::kinect)
