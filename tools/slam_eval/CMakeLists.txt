# Trajectory evaluator: Kuemmerle et al. relation metric, ATE (SE(2)-aligned), RPE.
add_library(slam_eval_lib STATIC src/trajectory_eval.cpp)
add_library(slam::eval ALIAS slam_eval_lib)
target_include_directories(slam_eval_lib PUBLIC include)
target_link_libraries(slam_eval_lib PUBLIC slam::io mrpt::poses)
slam_warnings(slam_eval_lib)

add_executable(slam_eval src/main.cpp)
target_link_libraries(slam_eval PRIVATE slam_eval_lib slam::config)
slam_warnings(slam_eval)

add_executable(slam_relations src/relations_main.cpp)
target_link_libraries(slam_relations PRIVATE slam_eval_lib slam::config)
slam_warnings(slam_relations)

slam_test(slam_eval_test
  SOURCES src/trajectory_eval_test.cpp src/main_test.cpp src/real_data_test.cpp src/relations_test.cpp src/consistency_main_test.cpp
  LIBS slam_eval_lib slam::io)
if(TARGET slam_eval_test)
  add_dependencies(slam_eval_test slam_eval slam_relations slam_consistency)
  target_compile_definitions(slam_eval_test PRIVATE SLAM_EVAL_EXE="$<TARGET_FILE:slam_eval>"
                                                    SLAM_RELATIONS_EXE="$<TARGET_FILE:slam_relations>"
                                                    SLAM_CONSISTENCY_EXE="$<TARGET_FILE:slam_consistency>")
endif()

add_executable(slam_consistency src/consistency_main.cpp)
target_link_libraries(slam_consistency PRIVATE slam::io slam::pose_graph slam::config)
slam_warnings(slam_consistency)
