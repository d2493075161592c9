# The command lines of every executable and script (common/cli.hpp): --help and --version exit 0,
# an unknown option or a bad value exits 2 naming it; and the JSON files the programs write and
# read (common/json_file.hpp).
# (A pattern may not hold a semicolon: CMake would split it; "." stands for one.)
set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(_version "thinfsi ${PROJECT_VERSION}")
function(cli_test name status pattern)
  add_test(NAME cli_${name} COMMAND bash ${_expect} ${status} ${pattern} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli TIMEOUT 60)
endfunction()

# Every executable: --help (usage, exit 0), --version ("NAME thinfsi X.Y.Z", exit 0), an unknown
# option (exit 2, named, pointing at --help).
# (The benchmarks are added after the tests: their targets are named, not looked up.)
set(_executables coordinator fluid_service structure_service rigid_structure_service fluid_run
                 structure_run plate_run thinfsi-keys thinfsi-recording thinfsi-replay)
if(THINFSI_BUILD_BENCHMARKS)
  list(APPEND _executables bench_zmq_roundtrip)
  if(TARGET thinfsi_fluid_model AND TARGET thinfsi_rod_model)
    list(APPEND _executables bench_coupling)
  endif()
  list(APPEND _executables bench_implicit_piston bench_band_windows)
  # The Google Benchmark programs: benchmark's own --help, the project's --version.
  foreach(exe bench_fluid bench_rod bench_ghost bench_recording)
    cli_test(${exe}_help 0 "--benchmark_filter" $<TARGET_FILE:${exe}> --help)
    cli_test(${exe}_version 0 "^${exe} ${_version}$" $<TARGET_FILE:${exe}> --version)
    cli_test(${exe}_unknown_option 2 "unrecognized command-line flag: --bogus"
             $<TARGET_FILE:${exe}> --bogus)
  endforeach()
  cli_test(bench_fluid_bad_fma_pipes 2 "--fma-pipes must be a whole number from 1 to 8.*got '0'"
           $<TARGET_FILE:bench_fluid> --fma-pipes=0)
endif()
foreach(exe ${_executables})
  if(TARGET ${exe} OR exe MATCHES "^bench_")
    cli_test(${exe}_help 0 "^Usage: [^ ]*${exe} " $<TARGET_FILE:${exe}> --help)
    cli_test(${exe}_version 0 "^${exe} ${_version}$" $<TARGET_FILE:${exe}> --version)
    cli_test(${exe}_unknown_option 2 "^${exe}: .*--bogus.*. run with --help"
             $<TARGET_FILE:${exe}> --bogus)
  endif()
endforeach()

# Bad values name the option and the value.
set(_case ${PROJECT_SOURCE_DIR}/cases/plate_18.textproto)
if(TARGET coordinator)
  cli_test(coordinator_bad_max_steps 2 "^coordinator: --max-steps: .*'abc'. run with --help"
           $<TARGET_FILE:coordinator> --case ${_case} --fluid tcp://127.0.0.1:1
           --structure tcp://127.0.0.1:2 --max-steps abc)
  cli_test(coordinator_missing_value 2 "^coordinator: --out: .*missing"
           $<TARGET_FILE:coordinator> --case ${_case} --out)
  cli_test(coordinator_needs_endpoints 2 "--fluid and --structure endpoints are required"
           $<TARGET_FILE:coordinator> --case ${_case})
endif()
# Several structures: one endpoint per structure, an index inside the list.
set(_two ${PROJECT_SOURCE_DIR}/cases/two_flags.textproto)
if(TARGET coordinator)
  cli_test(coordinator_one_endpoint_per_structure 2
           "1 --structure endpoints given, but the case lists 2 structures"
           $<TARGET_FILE:coordinator> --case ${_two} --fluid tcp://127.0.0.1:1
           --structure tcp://127.0.0.1:2 --out ${CMAKE_CURRENT_BINARY_DIR}/two_flags_endpoints)
endif()
if(TARGET structure_service)
  cli_test(structure_service_index_outside_the_list 2
           "structure 2 asked for, but the case lists 2 .give an index from 0 to 1."
           $<TARGET_FILE:structure_service> --case ${_two} --structure-index 2)
endif()
if(TARGET fluid_service)
  cli_test(fluid_service_bad_io_cpu 2 "--io-cpu: needs a CPU number >= 0. got 'one'"
           $<TARGET_FILE:fluid_service> --case ${_case} --io-cpu one)
  cli_test(fluid_service_remote_endpoint 2 "not a loopback address.*--allow-remote"
           $<TARGET_FILE:fluid_service> --case ${_case} --endpoint tcp://10.0.0.1:5555)
endif()
if(TARGET rigid_structure_service)
  cli_test(rigid_structure_service_bad_point 2 "--points.*1,x"
           $<TARGET_FILE:rigid_structure_service> --points 0,0,1,x)
  cli_test(rigid_structure_service_odd_points 2 "--points needs pairs x,y.*got 3 numbers"
           $<TARGET_FILE:rigid_structure_service> --points 0,0,1)
  cli_test(rigid_structure_service_no_geometry 2 "give the structure with --points"
           $<TARGET_FILE:rigid_structure_service>)
endif()
if(TARGET plate_run)
  # No option at all: the usage and exit 2, not a run of minutes.
  cli_test(plate_run_no_arguments 2 "plate_run: no options given" $<TARGET_FILE:plate_run>)
  cli_test(plate_run_bad_flux 2 "--flux: unknown numerical flux 'upwind'"
           $<TARGET_FILE:plate_run> --flux upwind)
  cli_test(plate_run_bad_start 2 "--start: .*exact" $<TARGET_FILE:plate_run> --start cold)
  cli_test(plate_run_bad_limiter 2 "--limiter: unknown limiter 'minmod'"
           $<TARGET_FILE:plate_run> --limiter minmod)
  cli_test(plate_run_limiter 0 "^alpha 18.0 Mach 1.8 grid 17x10 flux roe limiter koren: lift"
           $<TARGET_FILE:plate_run> --limiter koren --nx 17 --ny 10 --max-time 0.05 --threads 1)
  cli_test(plate_run_bad_nx 2 "--nx: must be a number >= 1. got '0'" $<TARGET_FILE:plate_run>
           --nx 0)
  cli_test(plate_run_bad_mach 2 "--mach: must be a supersonic Mach number.* got '0.8'"
           $<TARGET_FILE:plate_run> --mach 0.8)
  cli_test(plate_run_bad_alpha 2 "--alpha: must be an angle in degrees between -45 and 45.* got '60'"
           $<TARGET_FILE:plate_run> --alpha 60)
  # Past the detachment angle: said at the start, the run completes with nan exact values.
  cli_test(plate_run_detached 0 "no attached-shock reference: the angle of attack 25.00 deg"
           $<TARGET_FILE:plate_run> --alpha 25 --nx 17 --ny 10 --max-time 0.05 --threads 1)
  cli_test(plate_run_detached_summary 0 "^alpha 25.0 Mach 1.8 .*lift [0-9.]+ .exact nan"
           $<TARGET_FILE:plate_run> --alpha 25 --nx 17 --ny 10 --max-time 0.05 --threads 1)
  # the exact windward plateau at Mach 2.5 and 10 degrees (1.6611 at Mach 1.8)
  cli_test(plate_run_mach 0 "^alpha 10.0 Mach 2.5 grid 17x10 .*p_w [0-9.]+ .exact 1.8639"
           $<TARGET_FILE:plate_run> --alpha 10 --mach 2.5 --nx 17 --ny 10 --max-time 0.05 --threads 1)
endif()
if(TARGET fluid_run)
  cli_test(fluid_run_no_case 2 "^fluid_run: case is required" $<TARGET_FILE:fluid_run>)
  cli_test(fluid_run_bad_threads 2 "--threads: must be a number >= 0. got 'many'"
           $<TARGET_FILE:fluid_run> ${PROJECT_SOURCE_DIR}/cases/sod_x.textproto --threads many)
  # A coupled case: fluid_run says which program runs it.
  cli_test(fluid_run_coupled_case 2 "is a coupled case .*: run it with deploy/launch.sh"
           $<TARGET_FILE:fluid_run> ${_case})
endif()
if(TARGET structure_run)
  cli_test(structure_run_two_cases 2 "^structure_run: .*b.textproto"
           $<TARGET_FILE:structure_run> a.textproto b.textproto)
endif()

# The shell scripts: --help prints the usage (and builds nothing), --version the project's,
# an unknown option exits 2.
foreach(script deploy/launch.sh deploy/run.sh deploy/build.sh deploy/test.sh
               deploy/install-deps.sh scripts/bench_messaging.sh scripts/profile_flexible.sh
               scripts/validate_flexible.sh scripts/validate_plate.sh scripts/implicit_sweep.sh
               scripts/bench_curve.sh scripts/fuzz.sh scripts/bench_recording.sh
               scripts/implicit_flexible_grids.sh
               scripts/count_curve_recording.sh scripts/against_clawpack.sh
               scripts/mpi_memory.sh)
  string(REGEX REPLACE "[/.]" "_" _name ${script})
  cli_test(${_name}_help 0 "^Usage: ${script}" ${PROJECT_SOURCE_DIR}/${script} --help)
  cli_test(${_name}_version 0 "${_version}$" ${PROJECT_SOURCE_DIR}/${script} --version)
endforeach()
foreach(script deploy/launch.sh scripts/bench_messaging.sh scripts/profile_flexible.sh
               scripts/validate_flexible.sh scripts/validate_plate.sh scripts/implicit_sweep.sh
               scripts/bench_curve.sh scripts/bench_recording.sh scripts/implicit_flexible_grids.sh
               scripts/count_curve_recording.sh scripts/against_clawpack.sh
               scripts/mpi_memory.sh)
  string(REGEX REPLACE "[/.]" "_" _name ${script})
  cli_test(${_name}_unknown_option 2 "unknown option '--bogus'" ${PROJECT_SOURCE_DIR}/${script}
           --bogus)
endforeach()

# scripts/against_clawpack.sh: no Clawpack program, or an unknown problem, exits 2 naming it; with a
# stand-in for the Clawpack program the table holds its numbers and the interpolated CPU seconds.
cli_test(against_clawpack_no_claw_bin 2 "--claw-bin '/nonexistent/claw' is not an executable"
         ${PROJECT_SOURCE_DIR}/scripts/against_clawpack.sh --claw-bin /nonexistent/claw)
cli_test(against_clawpack_bad_problem 2 "--problems: unknown problem 'sod'"
         ${PROJECT_SOURCE_DIR}/scripts/against_clawpack.sh --claw-bin /bin/true --problems sod)
if(THINFSI_BUILD_BENCHMARKS)  # accuracy is added after the tests: named, not looked up
  add_test(NAME cli_against_clawpack_stand_in
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/against_clawpack_fake.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli_against_clawpack_stand_in PROPERTIES LABELS cli TIMEOUT 300)
endif()

# summary.json of a run whose case path holds quotes and backslashes: valid JSON that reads back
# the same path (fluid_run's, and the coordinator's through the launcher).
find_program(THINFSI_CLI_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET fluid_run AND THINFSI_CLI_PYTHON)
  add_test(NAME cli_fluid_run_summary_json_quotes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/summary_quotes.sh fluid $<TARGET_FILE:fluid_run>
                   ${PROJECT_SOURCE_DIR}/cases/sod_x.textproto ${CMAKE_CURRENT_BINARY_DIR}
                   ${THINFSI_CLI_PYTHON})
  set_tests_properties(cli_fluid_run_summary_json_quotes PROPERTIES LABELS cli TIMEOUT 120)
endif()
if(TARGET coordinator AND TARGET fluid_service AND TARGET rigid_structure_service AND
   THINFSI_CLI_PYTHON)
  add_test(NAME cli_coordinator_summary_json_quotes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/summary_quotes.sh coupled ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR}/cases/plate_18.textproto ${CMAKE_CURRENT_BINARY_DIR}
                   ${THINFSI_CLI_PYTHON})
  set_tests_properties(cli_coordinator_summary_json_quotes PROPERTIES LABELS "cli;coupled"
                       TIMEOUT 120)
endif()

# The JSON library's use: NaN as null, escaping, a damaged file refused naming it.
add_executable(cli_json_tests json_test.cpp)
target_link_libraries(cli_json_tests PRIVATE thinfsi_json thinfsi_coordinator_lib GTest::gtest_main
                                             thinfsi_warnings)
gtest_discover_tests(cli_json_tests PROPERTIES LABELS cli TIMEOUT 30)
