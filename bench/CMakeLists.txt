# Benchmarks (Google Benchmark). Results go to docs/performance.md; never timed in tests.
# main() of the Google Benchmark programs (bench_main.hpp): --version and exit 2 on an unknown flag.
add_library(thinfsi_bench_main INTERFACE)
target_include_directories(thinfsi_bench_main INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_bench_main INTERFACE thinfsi_cli benchmark::benchmark)

foreach(part fluid rod ghost cosim output)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
