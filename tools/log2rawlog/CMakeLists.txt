add_executable(log2rawlog main.cpp)
target_link_libraries(log2rawlog PRIVATE slam::io slam::odometry slam::config)
slam_warnings(log2rawlog)

slam_test(log2rawlog_test SOURCES log2rawlog_test.cpp LIBS slam::io)
if(TARGET log2rawlog_test)
  add_dependencies(log2rawlog_test log2rawlog)
endif()
