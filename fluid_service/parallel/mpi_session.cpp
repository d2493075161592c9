#include "mpi_session.hpp"

#include <cstdint>
#include <cstdlib>
#include <regex>
#include <stdexcept>
#include <string>

namespace thinfsi::fluid_parallel {

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) return;
  int provided = 0;
  // Only the main thread calls MPI (ZeroMQ and OpenMP threads never do).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

void MpiSession::abort(int status) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

std::array<int, 2> parse_process_grid(const std::string& grid) {
  if (grid.empty()) return {0, 0};
  std::smatch m;
  const std::regex form("([0-9]{1,6})x([0-9]{1,6})");
  if (!std::regex_match(grid, m, form))
    throw std::invalid_argument("--process-grid '" + grid +
                                "' is not PxQ (blocks along x times blocks along y, e.g. 2x2)");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

std::array<int, 2> parse_process_grid(const std::string& grid, int ranks) {
  if (grid.empty()) return {0, 0};
  const auto [p, q] = parse_process_grid(grid);
  if (p < 1 || q < 1 || std::int64_t(p) * q != ranks)
    throw std::invalid_argument("--process-grid " + grid + " has " +
                                std::to_string(std::int64_t(p) * q) +
                                " blocks but the service runs on " + std::to_string(ranks) +
                                " ranks; give P x Q = " + std::to_string(ranks) +
                                " (or leave it out: MPI_Dims_create chooses)");
  return {p, q};
}

}  // namespace thinfsi::fluid_parallel
