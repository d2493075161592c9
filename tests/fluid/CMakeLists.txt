# All fluid tests in one executable; every tests/fluid/*.cpp is part of it.
file(GLOB FLUID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fluid_tests ${FLUID_TEST_SOURCES})
target_link_libraries(fluid_tests PRIVATE thinfsi_fluid GTest::gtest_main thinfsi_warnings)
gtest_discover_tests(fluid_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fluid)
