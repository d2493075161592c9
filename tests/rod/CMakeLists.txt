# All rod tests in one executable; every tests/rod/*.cpp is part of it.
file(GLOB ROD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rod_tests ${ROD_TEST_SOURCES})
target_link_libraries(rod_tests PRIVATE thinfsi_rod GTest::gtest_main thinfsi_warnings)
if(TARGET thinfsi_rod_app)
  target_link_libraries(rod_tests PRIVATE thinfsi_rod_app)
  target_compile_definitions(rod_tests PRIVATE THINFSI_ROD_APP=1)
endif()
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (avx512fintrin.h) for
# the dense matrices of the test-only eigen and LU checks; the library itself is warning-free.
target_compile_options(rod_tests PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(rod_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rod)

# The standalone run end to end on the committed case (shortened): it must finish and write HDF5.
if(TARGET structure_run)
  add_test(NAME rod_structure_run_cantilever
           COMMAND structure_run ${PROJECT_SOURCE_DIR}/cases/rod_cantilever.textproto
                   --set newmark.end_time=1.0 --output ${CMAKE_CURRENT_BINARY_DIR}/rod_cantilever.h5)
  set_tests_properties(rod_structure_run_cantilever PROPERTIES LABELS rod TIMEOUT 60)
endif()
