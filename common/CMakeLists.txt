# Shared helpers for the executables: case files (protobuf text format) and HDF5 output.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(thinfsi_common STATIC ${COMMON_SOURCES})
target_include_directories(thinfsi_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${HDF5_INCLUDE_DIRS})
target_link_libraries(thinfsi_common PUBLIC protobuf::libprotobuf ${HDF5_C_LIBRARIES} thinfsi_flags
                                     PRIVATE thinfsi_warnings)
