# Rod benchmarks: one Newmark step of the paper's 50-element rod, and its parts.
add_executable(bench_rod bench_rod.cpp)
target_link_libraries(bench_rod PRIVATE thinfsi_rod thinfsi_bench_main thinfsi_warnings)
