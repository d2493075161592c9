// Drivers that build a thinfsi::fluid::Solver with the ghost fluid hook directly (no case files):
// the supersonic flat plate of docs/method.md 4.1 and the piston problem. Used by the tests, the
// benchmark, plate_run and scripts/validate_plate.sh.
//
// Units: rho_inf = 1, a_inf = 1, p_inf = 1 / gamma, so pressures scaled by rho a^2 and the
// nondimensional lift is the force normal to the stream divided by the chord c (= 1 here).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "fluid/exact_plate.hpp"
#include "fluid/fluxes.hpp"
#include "fluid/solver.hpp"
#include "ghost/interface.hpp"
#include "ghost/tip_refinement.hpp"

namespace thinfsi::ghost {

struct PlateSetup {
  double alpha_deg = 18;  // angle of attack; negative: nose down (the windward face above)
  int nx = 85, ny = 50;   // on [0, 1.7] x [0, 1]
  // Extra rows below y = 0 (the domain becomes [0, 1.7] x [-extra_below / ny, 1]); 0 is the
  // project's reading of the domain. See docs/validation.md for why it matters at 18 degrees.
  int extra_below = 0;
  double shift_y = 0;  // move the plate up by shift_y * h (tests the tip's place in its cell)
  // Give the rod from the trailing edge to the leading edge (its + face is then the lower one).
  bool reverse_nodes = false;
  // The same plate and stream turned by alpha about the leading edge: the plate lies along the
  // grid line y = 0.5 (+ shift_y h) from x = 0.35, and the stream comes at alpha to the x axis
  // (inflow on the left and, for alpha > 0, the bottom; the top for alpha < 0). The exact
  // reference is turned with it. A diagnostic of the grid's part in the errors (the ghost fluid
  // on a face along the grid against one across it): docs/validation.md, "The plate along the
  // grid".
  bool aligned = false;
  double mach = 1.8, gamma = 1.4;
  thinfsi::fluid::FluxKind flux = thinfsi::fluid::flux_kind<thinfsi::fluid::RoeFlux>;
  double cfl = 0.5;
  thinfsi::fluid::Limiter limiter = thinfsi::fluid::Limiter::kVanLeer;
  thinfsi::fluid::TimeIntegrator integrator = thinfsi::fluid::TimeIntegrator::kMidpointRK2;
  double thickness_cells = 0.5;  // h_s = thickness_cells * h
  double band_cells = 4.0;
  int ghost_order = 1;             // GhostOptions::order
  double tip_cells = -1;           // GhostOptions::tip_cells; < 0: that of ghost_options_of_order
  double tip_growth_cells = -1;    // GhostOptions::tip_growth_cells; < 0: the same
  double tip_growth_power = -1;    // GhostOptions::tip_growth_power; < 0: the same
  double tip_constant_cells = -1;  // GhostOptions::tip_constant_cells; < 0: the same
  // Static nested refinement around the two tips (ghost/tip_refinement.hpp; levels 0: none).
  // With it the tip treatment of the load is off (the levels resolve the tips instead) and the
  // time stepping is local (only the steady state counts); its thickness_cells is this one's.
  TipRefinementOptions refinement;
  // Steady criterion: the relative change of the lift per unit flow time over a window T_w,
  //   |L(t) - L(t - T_w)| / (|L(t)| T_w) < tol,  T_w = window,
  // checked every check_interval, at `checks` consecutive checks and after t >= min_time; or stop
  // at max_time. (The window keeps the limiter's 1e-5 flicker of the lift from being read as
  // unsteadiness.) Time unit: h_ref / a_inf with the chord = 1, so the stream crosses the chord in
  // 1 / 1.8.
  double tol = 1e-3, check_interval = 0.05, window = 0.5, min_time = 2.0, max_time = 40.0;
  int checks = 3;
  // From this flow time on, also the time means of the loads over the checks (PlateResult's
  // lift_mean and face_mean_*): the measure of a flow that does not settle (the Mach 3 plate's
  // windward shock keeps a limit cycle, docs/validation.md "The windward shock's limit cycle").
  // < 0: none.
  double average_from = -1;
  int threads = 0;
  // Start from the exact leading-edge wave solution instead of the free stream everywhere. An
  // impulsive start at 18 degrees (M = 1.08 behind the shock) leaves a detached bow shock that
  // does not wash out; see docs/ghost.md.
  bool exact_start = true;
  // Called at every check with the time, the lift and the two plateaus (p / p_inf), as they are
  // appended to the histories: lets a caller keep a long run's history even if it is stopped.
  std::function<void(double t, double lift, double p_windward, double p_leeward)> on_check;
};

struct Profile {
  std::string name;                   // "center", "above_le", "below_te"
  double y = 0;                       // the row's cell-centre ordinate
  std::vector<double> x, p, p_exact;  // p / p_inf at the row's cell centres
  std::vector<int> covered;           // 1 where the cell lies inside the rod's thickness
};

struct PlateResult {
  PlateSetup setup;
  // The exact reference; without an attached shock (past the detachment angle) lift_exact, the
  // error and the exact plateaus are NaN and the run starts from the free stream.
  thinfsi::fluid::PlateReference exact;
  bool exact_start = false;  // started from the exact leading-edge waves
  double lift = 0, lift_exact = 0, lift_error_pct = 0;
  double p_windward = 0, p_leeward = 0;  // p / p_inf, mean over the middle half of the chord
                                         // (windward: below nose-up, above nose-down)
  long steps = 0;
  double time = 0;      // flow time reached
  double rate = 0;      // last relative lift change per unit time
  bool steady = false;  // stopped by the criterion (false: max_time)
  double wall_seconds = 0, band_seconds = 0;
  std::size_t band_size = 0, corrected = 0, covered = 0;
  double tip_window_cells = 0;  // the tip treatment's window in cells (GhostFluid::tip_window)
  int levels = 0;               // refined levels (setup.refinement), their finest spacing, cells
  double finest_h = 0;
  std::size_t refined_cells = 0;
  std::vector<Profile> profiles;
  std::vector<double> face_s, face_p_windward, face_p_leeward;  // along the chord, p / p_inf
  // the face samples themselves, without the tip treatment (GhostFluid::face_pressures)
  std::vector<double> face_sample_windward, face_sample_leeward;
  std::vector<int> face_level;  // the refinement level of each face sample (0: the base grid)
  // With setup.average_from >= 0: the means over the checks at t >= average_from (their number:
  // averaged_checks; 0 and NaN or empty when none) of the lift, the plateaus and the face values.
  int averaged_checks = 0;
  double lift_mean = std::nan(""), p_windward_mean = std::nan(""), p_leeward_mean = std::nan("");
  std::vector<double> face_mean_p_windward, face_mean_p_leeward;
  std::vector<double> face_mean_sample_windward, face_mean_sample_leeward;
  std::vector<double> lift_history_t, lift_history;
  // the plateaus (p / p_inf, as p_windward, p_leeward) at the same times as lift_history
  std::vector<double> windward_history, leeward_history;
  std::vector<double> field_p, field_mach;  // final p / p_inf and Mach, row-major (j * nx + i)
};

Rod plate_rod(const PlateSetup& s);
// The exact reference of the plate of `s` (in the horizontal stream, before any turning).
thinfsi::fluid::PlateReference plate_reference_of(const PlateSetup& s);
PlateResult run_plate(const PlateSetup& s);

struct PistonSetup {
  int nx = 200, ny = 4;  // on [0, 1] x [0, ny / nx]
  double up = 0.5;       // piston speed (gas at rest: rho = 1, p = 1 / gamma, c = 1)
  double x_start = 0.2, t_end = 0.3, gamma = 1.4;
  thinfsi::fluid::FluxKind flux = thinfsi::fluid::flux_kind<thinfsi::fluid::RoeFlux>;
  double cfl = 0.5, thickness_cells = 0.5;
  int threads = 0;
  int ghost_order = 1;  // GhostOptions::order
};

struct PistonResult {
  double speed = 0, speed_exact = 0;  // measured between t_end / 2 and t_end
  double p_shocked = 0, p_shocked_exact = 0;
  double piston_x = 0;
  long steps = 0;
  std::size_t swept = 0;  // cells swept over by the rod, repaired by move_rod
};
PistonResult run_piston(const PistonSetup& s);

}  // namespace thinfsi::ghost