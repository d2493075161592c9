# The fluid library (numerics only: no sockets, no protobuf, no file parsing) and its executables.
file(GLOB FLUID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(thinfsi_fluid STATIC ${FLUID_SOURCES})
target_include_directories(thinfsi_fluid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_fluid PUBLIC OpenMP::OpenMP_CXX thinfsi_flags PRIVATE thinfsi_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ghost/CMakeLists.txt)
  add_subdirectory(ghost)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
