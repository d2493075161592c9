# The coordinator (issue 5): the coupled step of ALGORITHM.md section 0 over the protocol
# (thinfsi_coordinator_lib). Its executable (case file -> run) comes with the integration.
add_library(thinfsi_coordinator_lib STATIC src/coupled_step.cpp src/run.cpp)
target_include_directories(thinfsi_coordinator_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinfsi_coordinator_lib PUBLIC thinfsi_coupling PRIVATE thinfsi_warnings)
