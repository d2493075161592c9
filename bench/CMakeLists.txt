# Benchmarks (Google Benchmark). Results go to docs/performance.md; never timed in tests.
foreach(part fluid rod ghost cosim output)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
