find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(SQLite3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(nlohmann_json REQUIRED)
# libdeflate decodes the RGB-D frames' PNGs (png_decoder.cpp): several times faster than zlib.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
# ROS 1 bag storage from Debian, without find_package(rosbag_storage) (it pulls
# in ament's CMake and Python): its headers, and those of the libraries its
# headers include (Debian nests them one folder deeper), and its libraries.
set(ROS1_INCLUDE_DIRS /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
    /usr/include/rcutils /usr/include/ament_index_cpp)
set(ROS1_LIBRARIES rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader)

add_library(slam_io
  src/error.cpp
  src/address_space_cap.cpp
  src/atomic_file.cpp
  src/json_file.cpp
  src/output_folder.cpp
  src/npy.cpp
  src/npz.cpp
  src/sensor_log.cpp
  src/log_checks.cpp
  src/ece276a.cpp
  src/images.cpp
  src/png_decoder.cpp
  src/tum.cpp
  src/map_image.cpp
  src/carmen.cpp
  src/carmen_writer.cpp
  src/rawlog.cpp
  src/ros_messages.cpp
  src/bag_file.cpp
  src/bag_ros1.cpp
  src/bag_ros2.cpp
  src/rosbag.cpp
  src/format_detect.cpp
  src/occupancy_grid.cpp
)
add_library(slam::io ALIAS slam_io)
target_include_directories(slam_io PUBLIC include)
target_link_libraries(slam_io
  PUBLIC mrpt::obs mrpt::poses nlohmann_json::nlohmann_json
  PRIVATE mrpt::maps PkgConfig::LIBZIP ZLIB::ZLIB opencv_core opencv_imgcodecs opencv_imgproc
          SQLite::SQLite3 fastcdr ${ROS1_LIBRARIES} ${LIBDEFLATE_LIBRARY})
target_include_directories(slam_io SYSTEM PRIVATE ${ROS1_INCLUDE_DIRS} ${LIBDEFLATE_INCLUDE_DIR})
slam_warnings(slam_io)

slam_test(io_npy_test SOURCES src/npy_test.cpp src/npz_test.cpp LIBS slam::io PkgConfig::LIBZIP)
slam_test(io_ece276a_test SOURCES src/ece276a_test.cpp LIBS slam::io)
slam_test(io_tum_test SOURCES src/tum_test.cpp LIBS slam::io)
slam_test(io_map_image_test SOURCES src/map_image_test.cpp LIBS slam::io)
slam_test(io_carmen_test SOURCES src/carmen_test.cpp src/carmen_writer_test.cpp LIBS slam::io ZLIB::ZLIB)
slam_test(io_rawlog_test SOURCES src/rawlog_test.cpp LIBS slam::io)
slam_test(io_occupancy_grid_test SOURCES src/occupancy_grid_test.cpp src/format_detect_test.cpp LIBS slam::io mrpt::maps ZLIB::ZLIB)
slam_test(io_atomic_file_test SOURCES src/atomic_file_test.cpp src/json_file_test.cpp LIBS slam::io ZLIB::ZLIB)
slam_test(io_log_checks_test SOURCES src/log_checks_test.cpp LIBS slam::io)
slam_test(io_images_test SOURCES src/images_test.cpp src/png_decoder_test.cpp LIBS slam::io)
slam_test(io_rosbag_test SOURCES src/rosbag_test.cpp src/ros_messages_test.cpp LIBS slam::io)
