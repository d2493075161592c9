// fluid_service/parallel/collectives.hpp on however many ranks mpirun starts (tests/mpi/
// CMakeLists.txt runs it on 1 to 7): the minimum of the ranks' values, whichever rank holds it
// and with a power of two of ranks or not, and every rank's blocks in rank order, on every
// rank, several times in a row (successive calls must not take each other's messages); and
// MpiTeam::gather_items, items dealt back into item order on rank 0, or there the error of the
// rank that failed (rank 0's own as it is), passing over an echo of it. Prints what is wrong and
// exits 1, else exits 0.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "collectives.hpp"
#include "coupling/errors.hpp"
#include "coupling/models.hpp"
#include "fluid/solver.hpp"
#include "mpi_team.hpp"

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
  // Item k is rank (3 k + 1) mod n's, 2 numbers each; then rank `holder` fails its part, and
  // rank 0 too with the echo of it (fluid::NonPhysicalElsewhere), which must not be the one
  // reported.
  {
    thinfsi::fluid_parallel::MpiTeam team(MPI_COMM_WORLD, 64, 64, {n, 1}, {});
    const int items = 11;
    std::vector<int> owners(items);
    std::vector<double> mine;
    for (int k = 0; k < items; ++k) {
      owners[std::size_t(k)] = (3 * k + 1) % n;
      if (owners[std::size_t(k)] == rank) mine.push_back(k), mine.push_back(-0.5 * k);
    }
    for (int holder = -1; holder < n; ++holder) {
      const std::string own = "rank " + std::to_string(holder) + "'s own failure";
      std::exception_ptr failed;
      // (an odd rank's failure a pressure request's: rank 0 reports it as one)
      if (rank == holder)
        failed = holder % 2 ? std::make_exception_ptr(thinfsi::coupling::PressureRequestError(
                                  thinfsi::coupling::ErrorCode::model_failure, own))
                            : std::make_exception_ptr(std::runtime_error(own));
      if (rank == 0 && holder > 0)
        failed = std::make_exception_ptr(thinfsi::fluid::NonPhysicalElsewhere("an echo"));
      std::string error = "none";
      std::vector<double> got;
      try {
        got = team.gather_items(mine, owners, 2, failed);
      } catch (const thinfsi::coupling::PressureRequestError& e) {
        error = "PressureRequestError " + e.info().message;
      } catch (const thinfsi::coupling::ModelError& e) {
        error = "ModelError " + e.info().message;
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::string expected = "none";
      if (rank == 0 && holder == 0) expected = own;
      if (rank == 0 && holder > 0)
        expected = std::string(holder % 2 ? "PressureRequestError" : "ModelError") +
                   " fluid rank " + std::to_string(holder) + " of " + std::to_string(n) + ": " +
                   own;
      bool right = error == expected && (rank == 0 && holder < 0 ? true : got.empty());
      if (rank == 0 && holder < 0) {
        right = right && got.size() == 2 * std::size_t(items);
        for (int k = 0; right && k < items; ++k)
          right = got[2 * std::size_t(k)] == k && got[2 * std::size_t(k) + 1] == -0.5 * k;
      }
      if (!right) {
        std::fprintf(stderr,
                     "rank %d of %d: gather_items with rank %d failed: '%s', expected '%s'\n", rank,
                     n, holder, error.c_str(), expected.c_str());
        ++failures;
      }
    }
  }
  int any = failures;
  MPI_Allreduce(&failures, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0) std::printf("collectives on %d ranks: %s\n", n, any ? "FAILED" : "ok");
  MPI_Finalize();
  return any ? 1 : 0;
}
