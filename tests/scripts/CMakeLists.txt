# The post-processing scripts' own tests (Debian's python3; no build products needed).
find_program(THINFSI_SCRIPTS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(THINFSI_SCRIPTS_PYTHON)
  add_test(NAME scripts_energy_cycles
           COMMAND ${THINFSI_SCRIPTS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_energy_cycles.py)
  set_tests_properties(scripts_energy_cycles PROPERTIES LABELS scripts TIMEOUT 60)
  add_test(NAME scripts_plate_window_spans
           COMMAND ${THINFSI_SCRIPTS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plate_window_spans.py)
  set_tests_properties(scripts_plate_window_spans PROPERTIES LABELS scripts TIMEOUT 60)
endif()
