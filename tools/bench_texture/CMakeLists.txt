# Texture benchmark helper: colour error of a texture map against the simulator's true floor.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
add_library(texture_score STATIC src/texture_score.cpp)
target_include_directories(texture_score PUBLIC src)
target_link_libraries(texture_score PUBLIC opencv_core mrpt::poses PRIVATE opencv_imgcodecs opencv_imgproc)
slam_warnings(texture_score)

add_executable(texture_error src/texture_error.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(texture_error PRIVATE texture_score slam::eval slam::config opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
slam_warnings(texture_error)

slam_test(texture_error_test SOURCES src/texture_error_test.cpp
  LIBS texture_score slam::io opencv_imgcodecs nlohmann_json::nlohmann_json)
if(TARGET texture_error_test)
  add_dependencies(texture_error_test texture_error)
  target_compile_definitions(texture_error_test PRIVATE TEXTURE_ERROR_EXE="$<TARGET_FILE:texture_error>")
endif()
