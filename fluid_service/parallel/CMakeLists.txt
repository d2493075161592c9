# The fluid service on several MPI ranks: the row decomposition and the rank-0 leader. The
# numerical libraries stay MPI-free; only this library and fluid_service link MPI.
add_library(thinfsi_fluid_parallel STATIC band_plan.cpp call_message.cpp collectives.cpp failure.cpp
                                          gathered_sums.cpp
                                          mpi_session.cpp mpi_team.cpp process_grid.cpp ranks.cpp)
target_include_directories(thinfsi_fluid_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(thinfsi_fluid_parallel PUBLIC thinfsi_fluid_model MPI::MPI_CXX
                                             PRIVATE thinfsi_warnings)
