// The coupled step of ALGORITHM.md section 0 (the paper's Algorithm 1), driven over the
// protocol: CoupledRun::step() is the whole algorithm, one step from t_n to t_n+1.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/peer.hpp"

namespace thinfsi::coordinator {

using cosim::FluidPeer;
using cosim::InterfaceGeometry;
using cosim::InterfaceState;
using cosim::StructurePeer;

// dt_b = min(dx, dy) / max |v_S| over the rod's nodes: the rod may not cross more than one fluid
// cell per step. Infinity for a rod at rest.
double boundary_dt(const InterfaceGeometry& rod, double dx, double dy);

// The middle point of the interface (point n/2 of n), for the deflection history.
std::array<double, 2> middle_point(const InterfaceGeometry& rod);

// max |v_S| over the nodes.
double max_speed(const InterfaceGeometry& rod);

// The force on the structure, integral of (p_minus - p_plus) n ds (eq. 21 summed), with the
// quadrature weights (or the spacing of the points when there are none).
struct Load {
  double fx = 0, fy = 0;
};
Load integrate_load(const cosim::Quadrature& q, const cosim::Pressures& p);

// Where the fluid samples the load: the structure's quadrature points, their normals and the
// offset h_s / 2 to each face (ALGORITHM.md section 3, last item).
cosim::PressureQuery pressure_query(const InterfaceState& rod);

enum class Limiter { fluid_cfl, boundary, structure, output };
const char* limiter_name(Limiter limiter);

// What one step did, for the history file and the progress line.
struct StepRecord {
  std::int64_t step = 0;  // n + 1
  double time = 0.0;      // t_n+1
  double dt = 0.0;
  double dt_fluid = 0.0;      // dt_CFL reported by the fluid
  double dt_b = 0.0;          // boundary limit
  double dt_structure = 0.0;  // the structure's own limit (infinity if none)
  Limiter limiter = Limiter::fluid_cfl;
  double max_speed = 0.0;
  double residual = 0.0;  // the fluid's
  cosim::Energies energies;
  double fx = 0.0, fy = 0.0;  // force on the structure over the step (from the load at t_n), N/m
  double deflection_x = 0.0, deflection_y = 0.0;  // middle interface point minus its start
  int iterations = 0;                             // the structure's Newton iterations
  std::vector<double> totals, boundary_flux;      // the fluid's (empty if not reported)
  double step_seconds = 0.0;                      // wall time of the whole step
  double messaging_seconds = 0.0;                 // the part not spent inside a solver
};

class CoupledRun {
 public:
  CoupledRun(FluidPeer& fluid, StructurePeer& structure);

  // Handshake with both services and the structure's initial interface.
  void start();

  // One step of Algorithm 1 from t_n, never past t_stop (the next output or the end).
  StepRecord step(double t_stop);

  // One fluid-only step with the structure held (fixed, at rest): the steady-state phase that
  // some cases run before releasing the structure. Does not advance the coupled clock.
  StepRecord held_step(double t_stop, double t_held);

  // Both services write a checkpoint: <prefix>.fluid and <prefix>.structure.
  void checkpoint(const std::string& prefix);
  // Both services restore from those; the coupled clock and the interface follow the structure.
  void restore(const std::string& prefix);

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  const InterfaceState& interface() const { return interface_; }
  // The middle interface point at the start of the run (kept across a restart by the run loop).
  const std::array<double, 2>& middle0() const { return middle0_; }
  void set_middle0(const std::array<double, 2>& m) { middle0_ = m; }
  FluidPeer& fluid() { return fluid_; }
  StructurePeer& structure() { return structure_; }

 private:
  FluidPeer& fluid_;
  StructurePeer& structure_;
  InterfaceState interface_;  // the rod at t_n
  double dx_ = 0.0, dy_ = 0.0;
  double dt_fluid_ = 0.0;
  std::array<double, 2> middle0_{0.0,
                                 0.0};  // the middle interface point at the start  // dt_CFL of the
                                        // fluid's current state from its last reply (0: ask)
  double time_ = 0.0;
  std::int64_t steps_ = 0;
};

}  // namespace thinfsi::coordinator
