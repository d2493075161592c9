# All fluid tests in one executable; every tests/fluid/*.cpp is part of it.
file(GLOB FLUID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fluid_tests ${FLUID_TEST_SOURCES})
target_link_libraries(fluid_tests PRIVATE thinfsi_fluid GTest::gtest_main thinfsi_warnings)
# test_flux_docs.cpp reads the docs and the case schema from the source tree.
target_compile_definitions(fluid_tests PRIVATE THINFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fluid_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fluid)
