add_executable(common_tests test_case_digest.cpp test_case_file.cpp test_h5.cpp)
target_link_libraries(common_tests PRIVATE thinfsi_common thinfsi_proto GTest::gtest_main)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS common)
