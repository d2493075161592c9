// A rank's error on its way to rank 0, which reports it to the coordinator as the one process
// would have: rank 0's own error as it is, another rank's as "fluid rank R of N: ...". Two roads
// bring it: the agreement after a call (ranks.cpp) and, for a call that ends in a gather to rank 0,
// the gather itself (MpiTeam::row_sums, MpiTeam::gather_items), so that the call needs no
// agreement of its own. No MPI here.
#pragma once

#include <exception>
#include <string>

namespace thinfsi::fluid_parallel {

struct Failure {
  int code = 0;         // a coupling::ErrorCode
  std::string message;  // what the rank's error says
  // Only the echo of another rank's error (a block whose rows were fine while another's were not:
  // fluid::NonPhysicalElsewhere); the other rank says why, so its error is reported first.
  bool echo = false;
};

// What `error` (not null) says.
Failure failure_of(std::exception_ptr error);

// The order in which rank 0 reports the ranks' errors: the first rank's whose error is not an
// echo, else the first rank's. A smaller key goes first; `failed` false: no error.
int failure_key(bool failed, bool echo, int rank, int size);

// Rank 0 reports rank `rank`'s failure (`own`: rank 0's own error, thrown as it is).
[[noreturn]] void report(const Failure& failure, int rank, int size, std::exception_ptr own);

}  // namespace thinfsi::fluid_parallel
