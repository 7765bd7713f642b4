# carmen_drift: drifted odometry for logs whose poses are a reference (Radish corrected logs).
add_library(carmen_drift_lib STATIC drift.cpp)
target_include_directories(carmen_drift_lib PUBLIC .)
target_link_libraries(carmen_drift_lib PUBLIC mrpt::poses)
slam_warnings(carmen_drift_lib)

add_executable(carmen_drift main.cpp)
target_link_libraries(carmen_drift PRIVATE carmen_drift_lib slam::io slam::config)
slam_warnings(carmen_drift)

slam_test(carmen_drift_test SOURCES drift_test.cpp LIBS carmen_drift_lib slam::io)
if(TARGET carmen_drift_test)
  add_dependencies(carmen_drift_test carmen_drift)
  target_compile_definitions(carmen_drift_test PRIVATE CARMEN_DRIFT_EXE="$<TARGET_FILE:carmen_drift>")
endif()
