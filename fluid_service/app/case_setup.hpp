// From a fluid case file (proto/fluid_case.proto) to the values the fluid library takes.
//
// Everything is checked here, before anything runs: a value out of range is refused with the
// case file, the key, the value and what would be accepted.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/case_checks.hpp"
#include "fluid/obstacles.hpp"
#include "fluid/solver.hpp"

namespace thinfsi {
class FluidCase;
class CoupledCase;
}  // namespace thinfsi

namespace thinfsi::fluid_app {

struct Body {  // a thin rigid body (BodySpec)
  std::vector<std::array<double, 2>> points;
  double thickness = 0;
  std::array<double, 2> velocity{0, 0};
};

struct RiemannProblem {  // initial.riemann, kept for the comparison with the exact solution
  bool along_x = true;
  double position = 0;
  thinfsi::fluid::Primitive left, right;
};

struct Probe {  // a named point where the pressure is recorded: the cell (i, j) holding it
  std::string name;
  double x = 0, y = 0;
  int i = 0, j = 0;
};

struct StopRule {
  double end_time = 0;  // 0: no limit (then max_steps or steady_tolerance must be set)
  long max_steps = 0;   // 0: no limit
  double steady_tolerance = 0;
};

// A rod node followed in a coupled run's probes.csv (CoupledCase.rod_probes): rod `rod` (the
// structures' order), the node `from_tip` nodes before its last.
struct RodProbe {
  std::string name;
  int rod = 0;
  int from_tip = 0;
};

struct FluidSetup {
  std::string name;
  thinfsi::fluid::Grid grid;
  thinfsi::fluid::Gas gas;
  thinfsi::fluid::Boundaries boundaries;
  thinfsi::fluid::SolverOptions options;
  int ghost_order = 1;  // numerics.ghost_order (ghost::GhostOptions::order)
  std::function<thinfsi::fluid::Primitive(double, double)> initial;
  std::optional<RiemannProblem> riemann;  // set when the initial condition is a Riemann problem
  std::optional<Body> body;
  std::vector<thinfsi::fluid::Obstacle> obstacles;
  std::vector<Probe> probes;
  std::vector<RodProbe> rod_probes;  // coupled cases only
  StopRule stop;
  std::string output_directory;
  double output_interval = 0;
};

// Reads and checks a case file; `overrides` are "key=value" assignments applied in order.
// Throws thinfsi::common::CaseError naming the file and the key.
FluidSetup load_fluid_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from an already parsed message; `origin` names it in errors.
FluidSetup fluid_setup_from(const thinfsi::FluidCase& c, const std::string& origin);

// The fluid part of a coupled case (no body, no stop rule: the coordinator owns those).
// `check_memory` false: the caller checks the memory itself (a fluid on several ranks checks
// what each rank stores: fluid_rank_memory).
FluidSetup fluid_setup_from(const thinfsi::CoupledCase& c, const std::string& origin,
                            bool check_memory = true);

// The memory a fluid of nx x ny cells takes in a run (docs/reliability.md, "Bad inputs"): the
// solver's four fields of four doubles per cell (state, stage start, primitives, residual), the
// ghost fluid's dense cell index, and the snapshot buffers, all per cell with the halo; measured
// 192 bytes per cell.
inline constexpr int kFluidBytesPerCell = 250;
thinfsi::common::MemoryPart fluid_memory(int nx, int ny);

// What rank `rank` of a fluid on several ranks takes of an nx x ny grid: its block of mx x my
// cells with the halo at kFluidBytesPerCell, and on rank 0 the whole grid's fields gathered one at
// a time while it writes a snapshot or a checkpoint straight into the file (docs/performance.md,
// "Memory per rank": measured 18 bytes a cell of the grid; 66 on a file system that cannot
// reserve space, where the file is built in memory).
inline constexpr int kGatherBytesPerCell = 24;
std::vector<thinfsi::common::MemoryPart> fluid_rank_memory(int nx, int ny, int mx, int my,
                                                           int rank);

// The case a run used, in text format, for the run's folder.
std::string fluid_case_text(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace thinfsi::fluid_app