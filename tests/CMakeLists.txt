# Shared helpers for the GoogleTest suites, plus end-to-end tests of slam_app.
add_library(slam_test_support STATIC support/test_support.cpp)
target_include_directories(slam_test_support PUBLIC support)
target_link_libraries(slam_test_support PUBLIC GTest::gtest)
target_compile_definitions(slam_test_support PRIVATE SLAM_DATA_DIR="${SLAM_DATA_DIR}")
slam_warnings(slam_test_support)

slam_test(slam_app_cli_test SOURCES slam_app_cli_test.cpp LIBS slam::io)
add_dependencies(slam_app_cli_test slam_app)

slam_test(carmen_accuracy_test SOURCES carmen_accuracy_test.cpp LIBS slam::eval)
add_dependencies(carmen_accuracy_test slam_app)

slam_test(slam_app_runs_test SOURCES slam_app_runs_test.cpp LIBS slam::io)
if(TARGET slam_app_runs_test)
  target_compile_definitions(slam_app_runs_test PRIVATE SLAM_SIM_EXE="$<TARGET_FILE:slam_sim>")
  add_dependencies(slam_app_runs_test slam_app slam_sim)
endif()
