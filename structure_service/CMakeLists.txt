# The rod solver: numerics only (no files, no protobuf, no sockets) in thinfsi_rod; the
# case file and HDF5 output live in app/ with the structure_run executable.
file(GLOB ROD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(thinfsi_rod STATIC ${ROD_SOURCES})
target_include_directories(thinfsi_rod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_rod PUBLIC Eigen3::Eigen thinfsi_flags PRIVATE thinfsi_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
