add_executable(bag_convert main.cpp)
target_link_libraries(bag_convert PRIVATE slam::io slam::odometry slam::config)
slam_warnings(bag_convert)
