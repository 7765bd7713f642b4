# slam_app: the command line; the pipeline library does the rest.
find_package(CLI11 REQUIRED)

add_executable(slam_app main.cpp)
target_link_libraries(slam_app PRIVATE slam::pipeline slam::config slam::parallel CLI11::CLI11)
slam_warnings(slam_app)
