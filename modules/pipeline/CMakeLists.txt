# The pipeline (KISS-ICP's facade is the model): the recording and its
# odometry, filter -> refine -> map rebuild, texture, rendering and the
# summary, composed by one class. The apps parse a command line and call it.
find_package(nlohmann_json REQUIRED)

add_library(slam_pipeline
  src/config.cpp
  src/recording.cpp
  src/progress.cpp
  src/map_outputs.cpp
  src/slam_stage.cpp
  src/refine_stage.cpp
  src/map_check.cpp
  src/texture_stage.cpp
  src/localize_stage.cpp
  src/initial_map.cpp
  src/pipeline.cpp
)
add_library(slam::pipeline ALIAS slam_pipeline)
target_include_directories(slam_pipeline PUBLIC include)
target_link_libraries(slam_pipeline
  PUBLIC slam::config slam::io slam::odometry slam::rbpf_slam slam::pose_graph slam::texture slam::localization
  PRIVATE nlohmann_json::nlohmann_json)
slam_warnings(slam_pipeline)

slam_test(pipeline_test
  SOURCES src/config_test.cpp src/slam_stage_test.cpp src/texture_stage_test.cpp
  LIBS slam::pipeline slam::parallel nlohmann_json::nlohmann_json)
slam_test(pipeline_map_check_test SOURCES src/map_check_test.cpp LIBS slam::pipeline nlohmann_json::nlohmann_json)
if(TARGET pipeline_map_check_test)
  # The synthetic worlds of the pose-graph tests.
  target_include_directories(pipeline_map_check_test PRIVATE ${CMAKE_SOURCE_DIR}/modules/pose_graph/src)
endif()
