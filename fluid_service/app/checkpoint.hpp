// Fluid checkpoints: the conserved state of every interior cell, the time and the step count,
// bit for bit, in HDF5 (written to NAME.partial and renamed, so an interrupted write never
// replaces a good checkpoint). Restoring gives a run that continues exactly as if it had not
// stopped (the halo is rebuilt from the boundary conditions every stage).
#pragma once

#include <string>

#include "fluid/solver.hpp"

namespace fluid_app {

void write_checkpoint(const fluid::Solver& solver, const std::string& path);

// Throws std::runtime_error naming the file and the mismatch when the checkpoint is of another
// grid or gas than `solver`'s.
void read_checkpoint(fluid::Solver& solver, const std::string& path);

}  // namespace fluid_app
