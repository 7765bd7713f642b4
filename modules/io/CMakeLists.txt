find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)

add_library(slam_io
  src/error.cpp
  src/atomic_file.cpp
  src/npy.cpp
  src/npz.cpp
  src/sensor_log.cpp
  src/ece276a.cpp
  src/images.cpp
  src/tum.cpp
  src/map_image.cpp
  src/carmen.cpp
  src/carmen_writer.cpp
  src/rawlog.cpp
)
add_library(slam::io ALIAS slam_io)
target_include_directories(slam_io PUBLIC include)
target_link_libraries(slam_io
  PUBLIC mrpt::obs mrpt::poses
  PRIVATE PkgConfig::LIBZIP ZLIB::ZLIB opencv_core opencv_imgcodecs opencv_imgproc)
slam_warnings(slam_io)

slam_test(io_npy_test SOURCES src/npy_test.cpp src/npz_test.cpp LIBS slam::io)
slam_test(io_ece276a_test SOURCES src/ece276a_test.cpp LIBS slam::io)
slam_test(io_tum_test SOURCES src/tum_test.cpp LIBS slam::io)
slam_test(io_map_image_test SOURCES src/map_image_test.cpp LIBS slam::io)
slam_test(io_carmen_test SOURCES src/carmen_test.cpp src/carmen_writer_test.cpp LIBS slam::io ZLIB::ZLIB)
slam_test(io_rawlog_test SOURCES src/rawlog_test.cpp LIBS slam::io)
