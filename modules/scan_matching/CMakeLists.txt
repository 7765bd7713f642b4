# Scan matching shared by the particle filter and the pose graph: the one
# point type and scan -> points rule, the grid interface the refiner reads
# (Grid2D) with the likelihood-grid backend, branch-and-bound correlative
# search and the damped Gauss-Newton pose refiner with a prior.
add_library(slam_scan_matching
  src/scan_points.cpp
  src/likelihood_grid.cpp
  src/branch_and_bound.cpp
  src/refiner.cpp
)
add_library(slam::scan_matching ALIAS slam_scan_matching)
target_include_directories(slam_scan_matching PUBLIC include)
target_link_libraries(slam_scan_matching PUBLIC mrpt::obs mrpt::poses PRIVATE Eigen3::Eigen)
slam_warnings(slam_scan_matching)

slam_test(scan_matching_test
  SOURCES src/scan_points_test.cpp src/likelihood_grid_test.cpp src/branch_and_bound_test.cpp src/refiner_test.cpp
  LIBS slam::scan_matching)
