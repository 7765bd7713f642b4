cmake_minimum_required(VERSION 3.22)
project(pf_slam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLAM_WERROR "Treat warnings in project code as errors" ON)
option(SLAM_BUILD_TESTS "Build the GoogleTest suites" ON)
set(SLAM_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the recorded real data sets (tests skip when absent)")

find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(mrpt-poses REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-obs REQUIRED)
find_package(mrpt-bayes REQUIRED)
find_package(mrpt-config REQUIRED)
find_package(mrpt-slam REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(ZLIB REQUIRED)

# Warnings for our own targets only (third-party headers are included as SYSTEM).
function(slam_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local)
  if(SLAM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(SLAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# slam_test(NAME src...): one GoogleTest executable registered with ctest.
function(slam_test name)
  if(NOT SLAM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} slam_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SLAM_DATA_DIR="${SLAM_DATA_DIR}"
    SLAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SLAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  slam_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(modules/io)
add_subdirectory(modules/odometry)
add_subdirectory(modules/rbpf_slam)
add_subdirectory(modules/pose_graph)
add_subdirectory(modules/texture)
add_subdirectory(modules/localization)
add_subdirectory(apps/slam_app)
add_subdirectory(tools)
if(SLAM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
