add_library(slam_rbpf_slam
  src/grid_map.cpp
  src/scan_geometry.cpp
  src/map_update.cpp
  src/map_evidence.cpp
  src/proposal.cpp
  src/resampling.cpp
  src/rbpf_slam.cpp
)
add_library(slam::rbpf_slam ALIAS slam_rbpf_slam)
target_include_directories(slam_rbpf_slam PUBLIC include)
target_link_libraries(slam_rbpf_slam PUBLIC slam::odometry slam::scan_matching mrpt::maps mrpt::obs mrpt::poses PRIVATE slam::parallel Eigen3::Eigen)
slam_warnings(slam_rbpf_slam)

slam_test(rbpf_slam_test
  SOURCES src/grid_map_test.cpp src/map_evidence_test.cpp src/proposal_test.cpp src/resampling_test.cpp src/rbpf_slam_test.cpp
  LIBS slam::rbpf_slam slam::parallel Eigen3::Eigen)
