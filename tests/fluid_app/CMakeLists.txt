add_executable(fluid_app_tests test_checkpoint.cpp test_fluid_run.cpp)
target_link_libraries(fluid_app_tests PRIVATE thinfsi_fluid_app GTest::gtest_main thinfsi_warnings)
target_compile_definitions(fluid_app_tests PRIVATE
  FLUID_RUN="$<TARGET_FILE:fluid_run>" CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
add_dependencies(fluid_app_tests fluid_run)
gtest_discover_tests(fluid_app_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fluid)
