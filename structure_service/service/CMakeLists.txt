# The rod as a coupling participant.
add_library(thinfsi_rod_model STATIC rod_model.cpp)
target_include_directories(thinfsi_rod_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(thinfsi_rod_model PUBLIC thinfsi_rod thinfsi_rod_app thinfsi_coupling
                                               thinfsi_common PRIVATE thinfsi_warnings)
add_executable(structure_service structure_service.cpp)
target_link_libraries(structure_service PRIVATE thinfsi_rod_model thinfsi_proto thinfsi_cli
                                                thinfsi_warnings)
