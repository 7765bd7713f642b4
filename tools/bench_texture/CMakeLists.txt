# Texture benchmark helper: colour error of a texture map against the simulator's true floor.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
add_executable(texture_error texture_error.cpp)
target_link_libraries(texture_error PRIVATE opencv_core opencv_imgcodecs opencv_imgproc)
slam_warnings(texture_error)
