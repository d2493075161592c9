add_executable(bench_ghost ${CMAKE_CURRENT_SOURCE_DIR}/bench_ghost.cpp)
target_link_libraries(bench_ghost PRIVATE thinfsi_ghost benchmark::benchmark thinfsi_warnings)
