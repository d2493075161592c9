# The Python package thinfsi (python/README.md). The build copies its sources into
# <build>/python/thinfsi and generates the protocol bindings (proto/*.proto -> thinfsi/_proto/
# *_pb2.py, python/generate_bindings.py) beside them, so <build>/python is a ready import root;
# `cmake --install` puts that package, bindings included, into THINFSI_PYTHON_INSTALL_DIR.
find_program(THINFSI_PYTHON_EXECUTABLE python3 PATHS /usr/bin NO_DEFAULT_PATH
             DOC "The Python that generates the bindings and runs the Python tests")
if(NOT THINFSI_PYTHON_EXECUTABLE)
  find_program(THINFSI_PYTHON_EXECUTABLE python3)
endif()
if(NOT THINFSI_PYTHON_EXECUTABLE)
  message(WARNING "No python3 found: the Python package (python/) is not built. Debian: "
                  "apt-get install python3, or pass -DTHINFSI_PYTHON_EXECUTABLE=/path/to/python3")
  return()
endif()

execute_process(COMMAND ${THINFSI_PYTHON_EXECUTABLE} -c
                        "import sys; print('lib/python%d.%d/site-packages' % sys.version_info[:2])"
                OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(THINFSI_PYTHON_INSTALL_DIR ${_site} CACHE STRING
    "Where the thinfsi package is installed, relative to the prefix (Debian's /usr/local: lib/python3/dist-packages)")

set(THINFSI_PYTHON_ROOT ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "The built package's import root")
set(_package ${THINFSI_PYTHON_ROOT}/thinfsi)

file(GLOB_RECURSE _sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} thinfsi/*.py)
set(_outputs)
foreach(_file IN LISTS _sources)
  add_custom_command(OUTPUT ${THINFSI_PYTHON_ROOT}/${_file}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/${_file} ${THINFSI_PYTHON_ROOT}/${_file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_file})
  list(APPEND _outputs ${THINFSI_PYTHON_ROOT}/${_file})
endforeach()

file(GLOB _protos CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/*.proto)
set(_bindings ${_package}/_proto/__init__.py)
foreach(_proto IN LISTS _protos)
  get_filename_component(_name ${_proto} NAME_WE)
  list(APPEND _bindings ${_package}/_proto/${_name}_pb2.py)
endforeach()
add_custom_command(
  OUTPUT ${_bindings}
  COMMAND ${THINFSI_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generate_bindings.py
          --proto-dir ${PROJECT_SOURCE_DIR}/proto --out ${_package}/_proto
          --protoc $<TARGET_FILE:protobuf::protoc>
  DEPENDS ${_protos} ${CMAKE_CURRENT_SOURCE_DIR}/generate_bindings.py
  COMMENT "Generating the Python bindings of proto/*.proto into ${_package}/_proto")

add_custom_target(thinfsi_python ALL DEPENDS ${_outputs} ${_bindings})
# Whatever runs the Python structure solver from the build depends on that target.
if(TARGET thinfsi_coupling_python)
  add_dependencies(thinfsi_coupling_python thinfsi_python)
endif()

install(DIRECTORY ${_package} DESTINATION ${THINFSI_PYTHON_INSTALL_DIR} COMPONENT python
        PATTERN __pycache__ EXCLUDE)
