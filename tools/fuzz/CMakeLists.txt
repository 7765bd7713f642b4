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
find_package(mrpt-io REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(ZLIB REQUIRED)
find_package(fastcdr REQUIRED)
find_package(SQLite3 REQUIRED)
# ROS 1 bag storage as modules/io links it (see there why not find_package).
set(ROS1_INCLUDE_DIRS /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
    /usr/include/rcutils /usr/include/ament_index_cpp)
set(ROS1_LIBRARIES rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader)

set(IO ${CMAKE_CURRENT_SOURCE_DIR}/../../modules/io)
add_compile_options(-Wall -Wextra)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(IO_LIBS mrpt::obs mrpt::poses mrpt::io PkgConfig::LIBZIP ZLIB::ZLIB opencv_core opencv_imgcodecs opencv_imgproc)

# The parsers under test, compiled from the io sources with coverage
# instrumentation (fuzzer-no-link) so libFuzzer sees their branches.
add_library(fuzz_io STATIC
  ${IO}/src/error.cpp
  ${IO}/src/atomic_file.cpp
  ${IO}/src/npy.cpp
  ${IO}/src/npz.cpp
  ${IO}/src/sensor_log.cpp
  ${IO}/src/carmen.cpp
  ${IO}/src/images.cpp
  ${IO}/src/ros_messages.cpp
  ${IO}/src/png_decoder.cpp
)
target_include_directories(fuzz_io PUBLIC ${IO}/include)
target_link_libraries(fuzz_io PUBLIC ${IO_LIBS} PkgConfig::LIBDEFLATE fastcdr)
target_compile_options(fuzz_io PUBLIC ${SANITIZE} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_io PUBLIC ${SANITIZE})

# fuzz_NAME from fuzz_NAME.cpp over the instrumented parser library LIB.
function(fuzz_target name lib)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

foreach(target npy npz carmen cdr png)
  fuzz_target(${target} fuzz_io)
endforeach()

# The rawlog reader without AddressSanitizer: MRPT's deserialisers size
# containers from the data, and load_rawlog bounds that with an address-space
# cap, which ASan (it reserves terabytes, and its operator new aborts on
# failure instead of throwing) cannot honour. UBSan and libFuzzer's RSS limit stay.
set(SANITIZE_UB -fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(fuzz_io_rawlog STATIC
  ${IO}/src/error.cpp
  ${IO}/src/atomic_file.cpp
  ${IO}/src/sensor_log.cpp
  ${IO}/src/address_space_cap.cpp
  ${IO}/src/rawlog.cpp
)
target_include_directories(fuzz_io_rawlog PUBLIC ${IO}/include)
target_link_libraries(fuzz_io_rawlog PUBLIC ${IO_LIBS})
target_compile_options(fuzz_io_rawlog PUBLIC ${SANITIZE_UB} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_io_rawlog PUBLIC ${SANITIZE_UB})
fuzz_target(rawlog fuzz_io_rawlog)

# The bag readers (ROS 1 through the uninstrumented rosbag_storage, ROS 2
# through sqlite3 + Fast-CDR): our code instrumented, the libraries sanitised
# only where they call into it.
add_library(fuzz_io_bag STATIC
  ${IO}/src/error.cpp
  ${IO}/src/atomic_file.cpp
  ${IO}/src/ros_messages.cpp
  ${IO}/src/bag_file.cpp
  ${IO}/src/bag_ros1.cpp
  ${IO}/src/bag_ros2.cpp
)
target_include_directories(fuzz_io_bag PUBLIC ${IO}/include PRIVATE ${ROS1_INCLUDE_DIRS})
target_link_libraries(fuzz_io_bag PUBLIC ${IO_LIBS} fastcdr SQLite::SQLite3 ${ROS1_LIBRARIES})
target_compile_options(fuzz_io_bag PUBLIC ${SANITIZE} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_io_bag PUBLIC ${SANITIZE})
fuzz_target(bag fuzz_io_bag)

# Writes the seed corpora (small valid inputs) with the io writers; not
# instrumented.
add_library(seeds_io STATIC
  ${IO}/src/error.cpp
  ${IO}/src/atomic_file.cpp
  ${IO}/src/npy.cpp
  ${IO}/src/npz.cpp
  ${IO}/src/sensor_log.cpp
  ${IO}/src/address_space_cap.cpp
  ${IO}/src/rawlog.cpp
  ${IO}/src/images.cpp
  ${IO}/src/ros_messages.cpp
  ${IO}/src/bag_file.cpp
  ${IO}/src/bag_ros1.cpp
  ${IO}/src/bag_ros2.cpp
)
target_include_directories(seeds_io PUBLIC ${IO}/include PRIVATE ${ROS1_INCLUDE_DIRS})
target_link_libraries(seeds_io PUBLIC ${IO_LIBS} fastcdr SQLite::SQLite3 ${ROS1_LIBRARIES})
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE seeds_io)
