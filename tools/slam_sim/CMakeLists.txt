# slam_sim: the data-set simulator (ECE276A format plus ground truth).
add_library(slam_sim_lib
  src/world.cpp
  src/floor_texture.cpp
  src/raycast.cpp
  src/trajectory.cpp
  src/sensors.cpp
  src/kinect_render.cpp
  src/simulator.cpp
)
target_include_directories(slam_sim_lib PUBLIC include)
target_link_libraries(slam_sim_lib PUBLIC slam::io slam::odometry slam::kinect slam::parallel mrpt::poses PRIVATE slam::config)
slam_warnings(slam_sim_lib)

add_executable(slam_sim src/main.cpp)
target_link_libraries(slam_sim PRIVATE slam_sim_lib slam::config)
slam_warnings(slam_sim)

slam_test(slam_sim_test
  SOURCES src/raycast_test.cpp src/sensors_test.cpp src/simulator_test.cpp src/carmen_output_test.cpp
  LIBS slam_sim_lib slam::io)
if(TARGET slam_sim_test)
  target_compile_definitions(slam_sim_test PRIVATE SLAM_SIM_EXE="$<TARGET_FILE:slam_sim>")
  add_dependencies(slam_sim_test slam_sim)
endif()
