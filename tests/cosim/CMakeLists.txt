# Tests of the co-simulation: the codec, the protocol in one process over inproc://, and
# real service processes over localhost tcp.
add_executable(cosim_protocol_tests case_digest_test.cpp codec_test.cpp protocol_test.cpp lookahead_test.cpp
                                   service_args_test.cpp implicit_test.cpp
                                   security_test.cpp curve_test.cpp recording_test.cpp
                                   run_folder_test.cpp idle_test.cpp signal_test.cpp)
target_link_libraries(cosim_protocol_tests PRIVATE thinfsi_coordinator_lib thinfsi_cli
                                                   GTest::gtest_main thinfsi_warnings)
gtest_discover_tests(cosim_protocol_tests PROPERTIES TIMEOUT 30 LABELS cosim)

# The accelerations of the implicit coupling scheme on plain vectors.
add_executable(coordinator_acceleration_tests acceleration_test.cpp)
target_link_libraries(coordinator_acceleration_tests PRIVATE thinfsi_coordinator_lib
                                                             GTest::gtest_main thinfsi_warnings)
gtest_discover_tests(coordinator_acceleration_tests PROPERTIES TIMEOUT 30 LABELS cosim)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/process_test.cpp)
  find_program(THINFSI_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT THINFSI_DEBIAN_PYTHON)
    find_program(THINFSI_DEBIAN_PYTHON python3)
  endif()
  add_executable(cosim_process_tests process_test.cpp)
  target_link_libraries(cosim_process_tests PRIVATE thinfsi_coordinator_lib GTest::gtest_main
                                                    thinfsi_warnings)
  target_compile_definitions(cosim_process_tests PRIVATE
    THINFSI_RIGID_SERVICE="$<TARGET_FILE:rigid_structure_service>"
    THINFSI_PYTHON="${THINFSI_DEBIAN_PYTHON}"
    THINFSI_PYTHON_SOLVER="${CMAKE_CURRENT_SOURCE_DIR}/../../python/structure_solver.py"
    THINFSI_PYTHON_PROTO_DIR="${THINFSI_PYTHON_PROTO_DIR}")
  add_dependencies(cosim_process_tests rigid_structure_service thinfsi_coupling_python)
  gtest_discover_tests(cosim_process_tests PROPERTIES TIMEOUT 60 LABELS cosim)
endif()

# The lookahead with the real fluid and rod models, served on threads in one process.
if(TARGET thinfsi_fluid_model AND TARGET thinfsi_rod_model)
  add_executable(cosim_lookahead_tests lookahead_models_test.cpp)
  target_link_libraries(cosim_lookahead_tests PRIVATE thinfsi_fluid_model thinfsi_rod_model
                                                      thinfsi_coordinator_lib thinfsi_proto
                                                      GTest::gtest_main thinfsi_warnings)
  target_compile_definitions(cosim_lookahead_tests PRIVATE THINFSI_ROOT="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(cosim_lookahead_tests PROPERTIES TIMEOUT 120 LABELS cosim)
endif()

# What the fuzzers found (docs/reliability.md, "Fuzzing"), with the real fluid model.
if(TARGET thinfsi_fluid_model)
  add_executable(cosim_fuzz_findings_tests fuzz_findings_test.cpp)
  target_link_libraries(cosim_fuzz_findings_tests PRIVATE thinfsi_fluid_model thinfsi_proto
                                                          GTest::gtest_main thinfsi_warnings)
  target_compile_definitions(cosim_fuzz_findings_tests PRIVATE THINFSI_ROOT="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(cosim_fuzz_findings_tests PROPERTIES TIMEOUT 60 LABELS "cosim;fuzz")
endif()
