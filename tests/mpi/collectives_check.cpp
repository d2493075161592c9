// fluid_service/parallel/collectives.hpp on however many ranks mpirun starts (tests/mpi/
// CMakeLists.txt runs it on 1 to 7): the minimum of the ranks' values, whichever rank holds it
// and with a power of two of ranks or not, and every rank's blocks in rank order, on every
// rank, several times in a row (successive calls must not take each other's messages). Prints
// what is wrong and exits 1, else exits 0.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "collectives.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, n = 1, failures = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  using thinfsi::fluid_parallel::all_blocks;
  using thinfsi::fluid_parallel::min_over_ranks;
  for (int round = 0; round < 3 * n; ++round) {
    const int holder = round % n;  // the rank with the smallest value this time
    const double mine = rank == holder ? -1.5 - round : 10.0 + std::sin(double(rank + round));
    const double got = min_over_ranks(MPI_COMM_WORLD, mine, 21);
    if (got != -1.5 - round) {
      std::fprintf(stderr, "rank %d of %d, round %d: minimum %.17g, expected %.17g\n", rank, n,
                   round, got, -1.5 - round);
      ++failures;
    }
    const int block[3] = {rank, 100 * rank + round, -rank};
    const std::vector<int> all = all_blocks(MPI_COMM_WORLD, block, 3, 22);
    for (int r = 0; r < n; ++r)
      if (all.size() != 3 * std::size_t(n) || all[3 * r] != r ||
          all[3 * r + 1] != 100 * r + round || all[3 * r + 2] != -r) {
        std::fprintf(stderr, "rank %d of %d, round %d: block %d wrong\n", rank, n, round, r);
        ++failures;
        break;
      }
  }
  int any = failures;
  MPI_Allreduce(&failures, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0) std::printf("collectives on %d ranks: %s\n", n, any ? "FAILED" : "ok");
  MPI_Finalize();
  return any ? 1 : 0;
}
