// Errors of the rod library. Messages say what is wrong, the value, where, and how to fix it.
#pragma once

#include <stdexcept>
#include <string>

namespace thinfsi::rod {

// Invalid parameters or inputs (a user error).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Newton-Raphson did not reach the residual tolerance within the iteration cap (or diverged). The
// rod's state is left as it was before the step.
class ConvergenceError : public Error {
 public:
  using Error::Error;
};

}  // namespace thinfsi::rod