add_executable(log2rawlog main.cpp)
target_link_libraries(log2rawlog PRIVATE slam::io slam::odometry)
slam_warnings(log2rawlog)
