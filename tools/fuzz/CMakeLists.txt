# Standalone project: libFuzzer targets for the io parsers, built with clang
# and sanitizers, apart from the main (gcc) build. Use run.sh.
cmake_minimum_required(VERSION 3.22)
project(slam_fuzz LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with CC=clang CXX=clang++ (see run.sh)")
endif()

find_package(mrpt-obs REQUIRED)
find_package(mrpt-poses REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(ZLIB REQUIRED)
find_package(fastcdr REQUIRED)

set(IO ${CMAKE_CURRENT_SOURCE_DIR}/../../modules/io)
add_compile_options(-Wall -Wextra)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The parsers under test, compiled from the io sources with coverage
# instrumentation (fuzzer-no-link) so libFuzzer sees their branches.
add_library(fuzz_io STATIC
  ${IO}/src/error.cpp
  ${IO}/src/atomic_file.cpp
  ${IO}/src/npy.cpp
  ${IO}/src/npz.cpp
  ${IO}/src/sensor_log.cpp
  ${IO}/src/carmen.cpp
  ${IO}/src/ros_messages.cpp
)
target_include_directories(fuzz_io PUBLIC ${IO}/include)
target_link_libraries(fuzz_io PUBLIC mrpt::obs mrpt::poses PkgConfig::LIBZIP ZLIB::ZLIB fastcdr)
target_compile_options(fuzz_io PUBLIC ${SANITIZE} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_io PUBLIC ${SANITIZE})

foreach(target npy npz carmen cdr)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE fuzz_io)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes the seed corpora (small valid inputs) with the io writers.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE fuzz_io)
