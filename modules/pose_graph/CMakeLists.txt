# Pose-graph refinement of a lidar trajectory (keyframes, scan matching,
# loop closures, MRPT SPA Levenberg-Marquardt).
find_package(mrpt-graphslam REQUIRED)

add_library(slam_pose_graph
  src/likelihood_grid.cpp
  src/scan_matcher.cpp
  src/refine.cpp
  src/consistency.cpp
)
add_library(slam::pose_graph ALIAS slam_pose_graph)
target_include_directories(slam_pose_graph PUBLIC include)
target_link_libraries(slam_pose_graph PUBLIC mrpt::obs mrpt::poses PRIVATE mrpt::graphslam Eigen3::Eigen Threads::Threads)
slam_warnings(slam_pose_graph)

add_subdirectory(${PROJECT_SOURCE_DIR}/tools/bench_refine ${CMAKE_BINARY_DIR}/tools/bench_refine)

slam_test(pose_graph_test SOURCES src/refine_test.cpp LIBS slam::pose_graph)
# The scan matcher's header is internal (src/); its test sits beside it.
slam_test(pose_graph_scan_matcher_test SOURCES src/scan_matcher_test.cpp LIBS slam::pose_graph)
slam_test(pose_graph_consistency_test SOURCES src/consistency_test.cpp LIBS slam::pose_graph)
