# Pose-graph refinement of a lidar trajectory, split as Cartographer's is:
# keyframes and submaps, the constraint builder (sequential matches and loop
# closures), the optimiser (MRPT SPA Levenberg-Marquardt with outlier
# rejection) and the pass that places the scans between keyframes.
find_package(mrpt-graphslam REQUIRED)

add_library(slam_pose_graph
  src/keyframes.cpp
  src/motion_prediction.cpp
  src/submaps.cpp
  src/constraint_builder.cpp
  src/optimizer.cpp
  src/non_keyframe_pass.cpp
  src/refine.cpp
  src/consistency.cpp
)
add_library(slam::pose_graph ALIAS slam_pose_graph)
target_include_directories(slam_pose_graph PUBLIC include)
target_link_libraries(slam_pose_graph PUBLIC mrpt::obs mrpt::poses PRIVATE slam::scan_matching slam::parallel mrpt::graphslam)
slam_warnings(slam_pose_graph)

slam_test(pose_graph_test SOURCES src/refine_test.cpp LIBS slam::pose_graph slam::parallel)
slam_test(pose_graph_loop_search_test SOURCES src/loop_search_test.cpp LIBS slam::pose_graph slam::scan_matching slam::parallel)
slam_test(pose_graph_consistency_test SOURCES src/consistency_test.cpp LIBS slam::pose_graph)
