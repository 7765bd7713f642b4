# tools
add_subdirectory(slam_eval)
add_subdirectory(log2rawlog)
add_subdirectory(carmen_drift)
add_subdirectory(bag_convert)
add_subdirectory(slam_sim)
add_subdirectory(bench_texture)
add_subdirectory(bench_refine)
