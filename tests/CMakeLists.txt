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

slam_test(rosbag_app_test SOURCES rosbag_app_test.cpp LIBS slam::eval slam::io mrpt::config)
add_dependencies(rosbag_app_test slam_app)

# tools/mcap2db3 (Python, PyPI mcap): skipped (exit 77) where the package is missing.
add_test(NAME mcap2db3_test COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/mcap2db3/mcap2db3_test.py
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:slam_app>)
set_tests_properties(mcap2db3_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
