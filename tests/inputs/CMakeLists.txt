# Bad inputs: every one refused with a clear message before anything runs (docs/reliability.md,
# "Bad inputs"). Units for the shared checks, then the real executables and the launcher.
if(TARGET thinfsi_case_check)
  add_executable(inputs_tests test_case_checks.cpp test_coupled_check.cpp)
  target_link_libraries(inputs_tests PRIVATE thinfsi_case_check thinfsi_coordinator_lib
                                             thinfsi_common thinfsi_proto GTest::gtest_main
                                             thinfsi_warnings)
  target_compile_definitions(inputs_tests PRIVATE THINFSI_ROOT="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(inputs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS inputs TIMEOUT 60)
endif()

if(TARGET coordinator AND TARGET fluid_service AND TARGET structure_service)
  add_executable(inputs_process_tests test_bad_inputs.cpp)
  target_link_libraries(inputs_process_tests PRIVATE GTest::gtest_main thinfsi_warnings)
  target_compile_definitions(inputs_process_tests PRIVATE
    THINFSI_ROOT="${PROJECT_SOURCE_DIR}" THINFSI_BUILD="${PROJECT_BINARY_DIR}")
  add_dependencies(inputs_process_tests coordinator fluid_service structure_service fluid_run
                   structure_run)
  gtest_discover_tests(inputs_process_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS inputs TIMEOUT 120)
endif()
