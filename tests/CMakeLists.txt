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

slam_test(rosbag_app_test SOURCES rosbag_app_test.cpp LIBS slam::eval slam::io mrpt::config)
add_dependencies(rosbag_app_test slam_app)

# tools/mcap2db3 (Python, PyPI mcap): skipped (exit 77) where the package is missing.
add_test(NAME mcap2db3_test COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/mcap2db3/mcap2db3_test.py
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:slam_app>)
set_tests_properties(mcap2db3_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The fault suite (tests/fault): hostile inputs and faults against slam_app in
# child processes, with inputs made from the simulator's data.
slam_test(fault_suite_test
  SOURCES fault/fault_suite_test.cpp fault/child_process.cpp fault/fault_inputs.cpp
  LIBS slam::io slam::odometry PkgConfig::LIBZIP ZLIB::ZLIB)
if(TARGET fault_suite_test)
  target_compile_definitions(fault_suite_test PRIVATE
    SLAM_APP_EXE="$<TARGET_FILE:slam_app>"
    SLAM_SIM_EXE="$<TARGET_FILE:slam_sim>"
    FAULT_WORLD_INI="${CMAKE_CURRENT_SOURCE_DIR}/fault/fault_world.ini")
  add_dependencies(fault_suite_test slam_app slam_sim)
endif()

# Localization on a saved map, end to end on simulated worlds (config/localize.ini).
slam_test(localize_app_test SOURCES localize_app_test.cpp LIBS slam::io)
if(TARGET localize_app_test)
  add_dependencies(localize_app_test slam_app slam_sim)
endif()
