# The halo exchange's transport alone, two ranks (docs/performance.md, "Scaling").
add_executable(bench_halo_exchange halo_exchange.cpp)
target_link_libraries(bench_halo_exchange PRIVATE MPI::MPI_CXX thinfsi_warnings)
# The band windows of each rank for a rod of a given shape, for the cost model (cost_model.py
# --windows).
add_executable(bench_band_windows band_windows.cpp)
target_link_libraries(bench_band_windows PRIVATE thinfsi_fluid_parallel thinfsi_ghost thinfsi_cli
                                                 thinfsi_warnings)
# Rank 0's joins of the row sums' gather (MpiTeam::row_sums), for the cost model.
add_executable(bench_row_sums_join row_sums_join.cpp)
target_link_libraries(bench_row_sums_join PRIVATE thinfsi_fluid_parallel thinfsi_bench_main
                                                  thinfsi_warnings)
