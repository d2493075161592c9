add_executable(common_tests test_case_digest.cpp test_case_file.cpp test_h5.cpp
                            test_openmp_defaults.cpp)
target_link_libraries(common_tests PRIVATE thinfsi_common thinfsi_proto GTest::gtest_main)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS common)

# fluid_run and fluid_service wait passively unless told otherwise (docs/running.md "Threads").
if(TARGET fluid_run AND TARGET fluid_service)
  add_test(NAME common_openmp_passive_wait
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_passive_wait.sh
                   $<TARGET_FILE:fluid_run> $<TARGET_FILE:fluid_service>)
  set_tests_properties(common_openmp_passive_wait PROPERTIES LABELS common TIMEOUT 60)
endif()
