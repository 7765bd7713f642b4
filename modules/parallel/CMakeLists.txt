# The one concurrency layer: a TBB task arena per run, parallel loops over
# independent items and the ordered pipeline (parallel work, in-order merge).
find_package(TBB REQUIRED)

add_library(slam_parallel src/parallel.cpp)
add_library(slam::parallel ALIAS slam_parallel)
target_include_directories(slam_parallel PUBLIC include)
target_link_libraries(slam_parallel PRIVATE TBB::tbb)
slam_warnings(slam_parallel)

slam_test(parallel_test SOURCES src/parallel_test.cpp LIBS slam::parallel)
