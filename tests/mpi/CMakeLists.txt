# The fluid service on several MPI ranks against one process (tests/mpi/test_ranks.sh): the
# launcher, mpirun (oversubscribed), the services and the coordinator, over loopback; and
# across two hosts made of network namespaces (tests/mpi/test_hosts.sh).
find_program(THINFSI_MPIRUN mpirun)
if(TARGET thinfsi_fluid_parallel)
  add_executable(mpi_process_grid_tests process_grid_test.cpp)
  target_link_libraries(mpi_process_grid_tests PRIVATE thinfsi_fluid_parallel GTest::gtest_main
                                                       thinfsi_warnings)
  gtest_discover_tests(mpi_process_grid_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi)
  add_executable(mpi_band_plan_tests band_plan_test.cpp)
  target_link_libraries(mpi_band_plan_tests PRIVATE thinfsi_fluid_parallel thinfsi_ghost
                                                    GTest::gtest_main thinfsi_warnings)
  gtest_discover_tests(mpi_band_plan_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "mpi;ghost")
  add_executable(mpi_call_message_tests call_message_test.cpp)
  target_link_libraries(mpi_call_message_tests PRIVATE thinfsi_fluid_parallel GTest::gtest_main
                                                       thinfsi_warnings)
  gtest_discover_tests(mpi_call_message_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi)
  add_executable(mpi_refused_step_check refused_step_check.cpp)
  target_link_libraries(mpi_refused_step_check PRIVATE thinfsi_fluid_parallel thinfsi_rod_model
                                                       thinfsi_proto thinfsi_warnings)
  target_compile_definitions(mpi_refused_step_check PRIVATE THINFSI_ROOT="${PROJECT_SOURCE_DIR}")
  if(THINFSI_MPIRUN)
    foreach(n 3 4)  # (rank 0's block, rows 0-20 or 0-15 of 60, lies away from the rod)
      add_test(NAME mpi_refused_step_${n}
               COMMAND sh -c "exec \"$0\" -np ${n} --oversubscribe --bind-to none \
                 $([ \"$(id -u)\" = 0 ] && echo --allow-run-as-root) \"$1\""
                       ${THINFSI_MPIRUN} $<TARGET_FILE:mpi_refused_step_check>)
      set_tests_properties(mpi_refused_step_${n} PROPERTIES LABELS mpi TIMEOUT 120
                           ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
    endforeach()
  endif()
  add_executable(mpi_collectives_check collectives_check.cpp)
  target_link_libraries(mpi_collectives_check PRIVATE thinfsi_fluid_parallel thinfsi_warnings)
  if(THINFSI_MPIRUN)
    foreach(n 1 2 3 4 5 6 7)
      add_test(NAME mpi_collectives_${n}
               COMMAND sh -c "exec \"$0\" -np ${n} --oversubscribe --bind-to none \
                 $([ \"$(id -u)\" = 0 ] && echo --allow-run-as-root) \"$1\""
                       ${THINFSI_MPIRUN} $<TARGET_FILE:mpi_collectives_check>)
      set_tests_properties(mpi_collectives_${n} PROPERTIES LABELS mpi TIMEOUT 60)
    endforeach()
  endif()
endif()
if(THINFSI_MPIRUN AND TARGET fluid_service AND TARGET rigid_structure_service)
  foreach(what flexible oblique plate restart probes obstacles order2 rods implicit errors)
    add_test(NAME mpi_${what} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ranks.sh
                                      ${CMAKE_BINARY_DIR} ${what})
    set_tests_properties(mpi_${what} PROPERTIES LABELS "mpi;coupled" TIMEOUT 900)
  endforeach()
  # The MPI collectives a coupled step makes, which the cost model counts on.
  find_program(THINFSI_MPICC mpicc)
  if(THINFSI_MPICC AND TARGET structure_service)
    add_test(NAME mpi_collectives_per_step
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/collectives_per_step.sh ${CMAKE_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR})
    set_tests_properties(mpi_collectives_per_step PROPERTIES LABELS "mpi;coupled" TIMEOUT 300)
  endif()
  # Two hosts in network namespaces (tests/mpi/test_hosts.sh): needs root, skipped without.
  add_test(NAME mpi_hosts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hosts.sh
                                  ${CMAKE_BINARY_DIR})
  set_tests_properties(mpi_hosts PROPERTIES LABELS "mpi;coupled;netns" TIMEOUT 600
                                            SKIP_RETURN_CODE 77)
endif()
