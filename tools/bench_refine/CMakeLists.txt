# Experiment driver: refinement from the odometry on CARMEN logs, loaded by the pipeline library as slam_app loads them.
add_executable(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE slam::pipeline slam::pose_graph slam::config slam::io)
slam_warnings(bench_refine)

slam_test(bench_refine_test SOURCES bench_refine_test.cpp LIBS slam::io)
if(TARGET bench_refine_test)
  add_dependencies(bench_refine_test bench_refine)
  target_compile_definitions(bench_refine_test PRIVATE BENCH_REFINE_EXE="$<TARGET_FILE:bench_refine>")
endif()
