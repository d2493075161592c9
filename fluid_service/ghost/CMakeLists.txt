# The ghost fluid method for thin open rods (docs/method.md 3): a StageHook of the fluid solver.
file(GLOB GHOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(thinfsi_ghost STATIC ${GHOST_SOURCES})
target_include_directories(thinfsi_ghost PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_ghost PUBLIC thinfsi_fluid thinfsi_flags PRIVATE thinfsi_warnings)

add_executable(plate_run ${CMAKE_CURRENT_SOURCE_DIR}/app/plate_run.cpp)
target_link_libraries(plate_run PRIVATE thinfsi_ghost thinfsi_cli thinfsi_warnings)
