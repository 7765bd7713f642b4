# Floor texture map, point clouds and octrees from RGB-D frames. PCL and
# OctoMap stay private: only floor_filter.cpp and cloud_export.cpp include
# PCL headers (slow to compile), only octomap_export.cpp includes OctoMap.
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation)
find_package(octomap REQUIRED)

add_library(slam_texture
  src/rgbd_cloud.cpp
  src/floor_filter.cpp
  src/texture_map.cpp
  src/frame_jobs.cpp
  src/cloud_export.cpp
  src/octomap_export.cpp
  src/texture_builder.cpp
)
add_library(slam::texture ALIAS slam_texture)
target_include_directories(slam_texture PUBLIC include)
target_include_directories(slam_texture SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(slam_texture
  PUBLIC slam::kinect slam::io mrpt::obs mrpt::poses
  PRIVATE slam::parallel pcl_common pcl_io pcl_filters pcl_sample_consensus pcl_segmentation ${OCTOMAP_LIBRARIES})
slam_warnings(slam_texture)

slam_test(texture_test
  SOURCES src/rgbd_cloud_test.cpp src/floor_filter_test.cpp src/frame_jobs_test.cpp src/texture_builder_test.cpp
  LIBS slam::texture slam::parallel)
# The export round-trip reads the files back with PCL's and OctoMap's own readers.
slam_test(texture_export_test SOURCES src/exports_test.cpp LIBS slam::texture pcl_common pcl_io ${OCTOMAP_LIBRARIES})
if(TARGET texture_export_test)
  target_include_directories(texture_export_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
