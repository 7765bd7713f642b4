# Monte-Carlo localization on a known map: the filter core (KLD-sampling,
# augmented-MCL recovery, clusters, convergence) reads the map and the scans
# through two small interfaces (models.hpp); FieldMap implements them with a
# likelihood field of the map (scan_matching::LikelihoodGrid).
add_library(slam_localization
  src/kld.cpp
  src/clusters.cpp
  src/localizer.cpp
  src/field_map.cpp
  src/smoothing.cpp
)
add_library(slam::localization ALIAS slam_localization)
target_include_directories(slam_localization PUBLIC include)
target_link_libraries(slam_localization PUBLIC slam::io slam::odometry slam::scan_matching mrpt::obs mrpt::poses)
slam_warnings(slam_localization)

slam_test(localization_test
  SOURCES src/kld_test.cpp src/clusters_test.cpp src/localizer_test.cpp src/field_map_test.cpp src/smoothing_test.cpp
  LIBS slam::localization)
