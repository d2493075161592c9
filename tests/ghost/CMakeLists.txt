# All ghost fluid tests in one executable; every tests/ghost/*.cpp is part of it. Coarse grids
# only (the fine grids are in scripts/validate_plate.sh).
file(GLOB GHOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ghost_tests ${GHOST_TEST_SOURCES})
target_link_libraries(ghost_tests PRIVATE thinfsi_ghost GTest::gtest_main thinfsi_warnings)
gtest_discover_tests(ghost_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ghost)
