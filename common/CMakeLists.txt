# Shared helpers for the executables: case files (protobuf text format) and HDF5 output.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(thinfsi_common STATIC ${COMMON_SOURCES})
target_include_directories(thinfsi_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${HDF5_INCLUDE_DIRS})
target_link_libraries(thinfsi_common PUBLIC protobuf::libprotobuf ${HDF5_C_LIBRARIES} thinfsi_flags
                                     PRIVATE OpenMP::OpenMP_CXX thinfsi_warnings)

# The project's version for every --version, from project(VERSION) in the top CMakeLists.txt.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.hpp @ONLY)

# Command lines (CLI11) with the project's common flags, and JSON files (nlohmann::json): header
# only, for every executable (common/cli.hpp, common/json_file.hpp).
add_library(thinfsi_cli INTERFACE)
target_include_directories(thinfsi_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(thinfsi_cli INTERFACE CLI11::CLI11)
add_library(thinfsi_json INTERFACE)
target_include_directories(thinfsi_json INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_json INTERFACE nlohmann_json::nlohmann_json)
