// MPI for the fluid service: initialised only when the process was started by mpirun (the
// launcher sets OMPI_COMM_WORLD_SIZE or PMIX_RANK), so a service started on its own is a
// one-rank run that touches no MPI at all, exactly as before.
#pragma once

#include <mpi.h>

#include <array>
#include <string>

namespace thinfsi::fluid_parallel {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }  // started by mpirun
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Stops every rank at once (a rank that cannot go on while the others wait for it).
  [[noreturn]] void abort(int status) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

// "PxQ": P blocks along x, Q along y (each may be 0: the caller checks). Returns {P, Q} ({0, 0}
// for "": choose). Throws std::invalid_argument naming the value and the fix.
std::array<int, 2> parse_process_grid(const std::string& grid);
// The same for a service on `ranks` ranks: P, Q >= 1 and P x Q = `ranks`.
std::array<int, 2> parse_process_grid(const std::string& grid, int ranks);

}  // namespace thinfsi::fluid_parallel
