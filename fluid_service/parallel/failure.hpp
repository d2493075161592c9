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
  // Which errors go first, smaller first (then the lower rank): 0 an error; k a step refused at
  // RK stage k (fluid_service::StepRefused: a block that failed at a stage hands the next stages
  // values that fail on other blocks, so the earliest stage is the cause); kEcho only the echo of
  // another rank's error (fluid::NonPhysicalElsewhere: that rank says why).
  int precedence = 0;
  static constexpr int kEcho = 64;
  // The error of a pressure request's half (coupling::PressureRequestError: the interface half
  // was done), reported as one again.
  bool pressure_request = false;
};

// What `error` (not null) says.
Failure failure_of(std::exception_ptr error);

// A failure as the bytes that travel between ranks (its code, kind and message; the precedence
// goes with the gathers' words and the agreement's key), and back.
std::string packed(const Failure& failure);
Failure unpacked(const std::string& bytes);

// The order in which rank 0 reports the ranks' errors (Failure::precedence, then the rank): a
// smaller key goes first. No failure (null): kNoFailureAt * size; failure_rank(key) is the rank
// of a key.
int failure_key(const Failure* failure, int rank, int size);
constexpr int kNoFailureAt = Failure::kEcho + 1;  // the key of no failure: kNoFailureAt * size
inline int failure_rank(int key, int size) {
  return key % size;
}

// Rank 0 reports rank `rank`'s failure (`own`: rank 0's own error, thrown as it is).
[[noreturn]] void report(const Failure& failure, int rank, int size, std::exception_ptr own);

}  // namespace thinfsi::fluid_parallel
