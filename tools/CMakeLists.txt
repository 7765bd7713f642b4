# tools
add_subdirectory(slam_eval)
