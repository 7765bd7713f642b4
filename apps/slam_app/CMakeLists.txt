add_library(slam_app_lib STATIC
  option_table.cpp
  app_config.cpp
  rosbag_input.cpp
  progress.cpp
  pipeline.cpp
  texture_stage.cpp
  refine_stage.cpp
  map_check.cpp
  slam_stage.cpp
)
target_include_directories(slam_app_lib PUBLIC .)
target_link_libraries(slam_app_lib PUBLIC slam::io slam::odometry slam::texture slam::pose_graph slam::rbpf_slam mrpt::config Threads::Threads)
slam_warnings(slam_app_lib)

add_executable(slam_app main.cpp)
target_link_libraries(slam_app PRIVATE slam_app_lib)
slam_warnings(slam_app)

slam_test(slam_app_options_test SOURCES option_table_test.cpp LIBS slam_app_lib)
slam_test(slam_app_texture_stage_test SOURCES texture_stage_test.cpp LIBS slam_app_lib)
slam_test(slam_app_slam_stage_test SOURCES slam_stage_test.cpp LIBS slam_app_lib)
slam_test(slam_app_map_check_test SOURCES map_check_test.cpp LIBS slam_app_lib)
if(TARGET slam_app_map_check_test)
  target_include_directories(slam_app_map_check_test PRIVATE ${CMAKE_SOURCE_DIR}/modules/pose_graph/src)
endif()
