add_library(slam_odometry
  src/motion_model.cpp
  src/wheel_odometry.cpp
  src/scan_odometry.cpp
  src/imu_heading.cpp
)
add_library(slam::odometry ALIAS slam_odometry)
target_include_directories(slam_odometry PUBLIC include)
target_link_libraries(slam_odometry PUBLIC slam::io mrpt::poses)
slam_warnings(slam_odometry)


slam_test(odometry_test
  SOURCES src/motion_model_test.cpp src/wheel_odometry_test.cpp src/scan_odometry_test.cpp src/imu_heading_test.cpp
  LIBS slam::odometry)
