// The small collectives of a step with costs the model can count (docs/performance.md, "The
// collectives of a step"): OpenMPI's non-blocking collectives (libnbc) gather and allgather
// linearly (N - 1 messages on a rank) and allreduce small values up and down a binomial tree
// (2 log2 N rounds); these take ceil(log2 N) rounds of one message each way (two more for a
// minimum on N ranks that are not a power of two). Each waits as wait_all does, giving its core
// up, and gives every rank the same bits as MPI would (a minimum, and blocks copied).
#pragma once

#include <mpi.h>

#include <functional>
#include <vector>

namespace thinfsi::fluid_parallel {

// The smallest of the ranks' values, on every rank: recursive doubling. `tag` keeps it apart
// from other messages of the communicator.
double min_over_ranks(MPI_Comm comm, double value, int tag);

// Every rank's values joined on rank 0 (empty elsewhere), up a binomial tree: log2 N rounds,
// rank 0 taking log2 N messages, each of the size its sender gives. join(to, next) adds to `to`,
// the values of a run of consecutive ranks, those of the run right after it (ranks r and r + 1,
// then r to r + 1 and r + 2 to r + 3, ...).
using Join = std::function<void(std::vector<double>& to, const std::vector<double>& next)>;
std::vector<double> tree_combine(MPI_Comm comm, std::vector<double> mine, int tag,
                                 const Join& join);

// tree_combine that appends: every rank's values in rank order.
std::vector<double> tree_gather(MPI_Comm comm, std::vector<double> mine, int tag);

// Every rank's `per` ints, in rank order, on every rank: Bruck's allgather.
std::vector<int> all_blocks(MPI_Comm comm, const int* mine, int per, int tag);

}  // namespace thinfsi::fluid_parallel
