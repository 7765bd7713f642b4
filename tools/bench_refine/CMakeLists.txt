# Experiment driver: refinement from raw odometry on CARMEN logs.
add_executable(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE slam::pose_graph slam::config slam::io slam::odometry)
slam_warnings(bench_refine)
