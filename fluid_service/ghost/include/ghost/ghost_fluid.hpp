// The two-sided ghost fluid method for a thin open rod (docs/method.md 3; the paper's eqs. 22-25)
// as a thinfsi::fluid::StageHook. Each RK stage:
//   before_fluxes:    gather the real (rho, u, v, p) of the band cells; extrapolate each side
//                     across the rod (eq. 22) into a sparse ghost store; reconstruct the ghost
//                     velocities (eq. 23) with the rod's velocity at the closest point. (A
//                     gather of the last extrapolation's bits on the same band keeps its values:
//                     a step's first stage after refresh().)
//   correct_residual: recompute the residual of the cells whose stencil (i-2..i+2, j-2..j+2)
//                     holds a covered cell or a cell across the rod, with that cell's ghost value
//                     for the own side; the residual of covered cells is zero.
//   after_update:     covered cells take their own side's ghost state (always physical).
// Between steps, move_rod() places the rod at its new position and gives the cells it swept
// over (or uncovered) the previous ghost state of the side they now belong to.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "fluid/solver.hpp"
#include "ghost/band.hpp"
#include "ghost/interface.hpp"

namespace thinfsi::ghost {

struct GhostOptions {
  double band_cells = 4.0;  // band half-width beyond h_s / 2, in cells (MUSCL 2 + reach)
  // 1: the paper's constant extrapolation along the normal (eq. 22 with a zero source).
  // 2: linear: the normal derivative is extrapolated first (limited), then the values from it,
  //    and eq. (23) reflects the normal velocity of the mirror point (docs/method.md section 3,
  //    "Second-order ghost values").
  int order = 1;
  // Tip treatment of the load (docs/method.md section 3, "Tip treatment of the load"): within a
  // window of arc length from a tip (at most a quarter of the rod), load_pressures() gives each
  // face the least-squares line through its pressures over the next window, extended to the tip.
  // The window is tip_cells cells on a grid of kTipReferenceCells cells along the rod or coarser;
  // on a finer one, of n cells along the rod, tip_cells (n / kTipReferenceCells)^tip_growth_power
  // cells, plus tip_growth_cells for each halving of h below it (tip_window()); tip_cells 0: none.
  double tip_cells = 0;
  double tip_growth_power = 0;
  double tip_growth_cells = 0;
  // Order 2 only: within this many cells of arc length from a tip (at most a quarter of the rod)
  // the normal derivative is zero, so the ghost values there are the constant ones of order 1: the
  // linear ones next to a sharp tip's waves leave a subsonic entropy layer along the face
  // (docs/method.md section 3, "Constant ghost values at the tips"); 0: linear up to the tips.
  double tip_constant_cells = 0;
};

// The options of a case's `numerics.ghost_order`: order 1 as the paper (no tip treatment), order
// 2 with the tip treatment over kTipCells cells: the length over which the scheme's capture of the
// waves of a sharp tip disturbs the face pressures (docs/validation.md), and the constant ghost
// values over the same cells.
inline constexpr double kTipCells = 12.0;
// The capture's disturbance along a face is the same function F of the distance in cells on every
// grid (for a tip at the same place in its cell), and its tail falls like a power of the cells,
// F ~ x^-q with q = 2-3 on the plate (docs/validation.md, "The tip's place in its cell, and a
// window that grows as the square root of its cells"). A window of W cells leaves of it
// O(h W^(1-q)) in the load, and the line's own error on a curved face is O((W h)^3); W ~ n^(1/2)
// makes them O(h^((q+1)/2)) and O(h^(3/2)). (Until 2026-12-18 the window grew by 4 cells per
// halving of h, on the reading that F decays exponentially; that leaves O(h / log^(q-1)).)
inline constexpr double kTipGrowthPower = 0.5;
inline constexpr double kTipGrowthCells = 0.0;
inline constexpr double kTipReferenceCells = 50.0;  // the paper's coarsest plate: 50 cells a chord
inline GhostOptions ghost_options_of_order(int order) {
  GhostOptions o;
  o.order = order;
  o.tip_cells = order == 2 ? kTipCells : 0.0;
  o.tip_growth_power = order == 2 ? kTipGrowthPower : 0.0;
  o.tip_growth_cells = order == 2 ? kTipGrowthCells : 0.0;
  o.tip_constant_cells = order == 2 ? kTipCells : 0.0;
  return o;
}

struct FacePressures {
  double p_plus = 0, p_minus = 0;  // on the + face (where n points) and on the - face
};

// Counters for the cost of the band work (seconds of wall time, accumulated).
struct GhostTimers {
  double build = 0, extrapolate = 0, fluxes = 0;
  long stages = 0;
  long solved = 0;  // extrapolations done (a gather that brings the last one's bits does none)
};

class GhostFluid final : public thinfsi::fluid::StageHook {
 public:
  GhostFluid(const thinfsi::fluid::Solver& solver, const Rod& rod, GhostOptions options = {});

  // New rod position (and velocities) for the next step. `U` is the solver's state at that
  // moment (solver.state()): cells the rod swept across or uncovered get the ghost state of the
  // side they are on now, extrapolated from the flow at the old position.
  void move_rod(const Rod& rod, thinfsi::fluid::Field4& U);
  // A move starts from the window of the last one; every kFreshWindow moves from the block again.
  static constexpr long kFreshWindow = 32;
  // The windows the last placement built the band in (1: its first held the upwind chains).
  int window_tries() const { return tries_; }

  void before_fluxes(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Field4& W) override;
  void correct_residual(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Field4& W,
                        thinfsi::fluid::Field4& R) override;
  void after_update(const thinfsi::fluid::Grid& grid, thinfsi::fluid::Field4& U) override;

  // Gather and extrapolate from a conserved state (e.g. solver.state() after a step), so that
  // face_pressures() sees the current flow.
  void refresh(const thinfsi::fluid::Field4& U);
  // p on each face of the rod at the centerline point xq with positive normal n: bilinear at
  // xq +- (h_s / 2) n from the values as seen from that face's side (real where the cell is on
  // that side, ghost otherwise).
  FacePressures face_pressures(Vec2 xq, Vec2 n) const;
  // The face pressures to integrate the load from: face_pressures(), with the tip treatment of
  // GhostOptions::tip_cells (tip_load.cpp). The same as face_pressures() when tip_cells is 0.
  FacePressures load_pressures(Vec2 xq, Vec2 n) const;
  // The arc length of the tip treatment's window, min(w h, L / 4) with
  // w = tip_cells max(1, n / 50)^tip_growth_power + tip_growth_cells max(0, log2(n / 50)) with
  // n = L / h and 50 = kTipReferenceCells; 0 without it.
  double tip_window() const;
  // Force per unit span on the rod, integral of (p_minus - p_plus) n ds by the midpoint rule with
  // `per_cell` points per cell length on each segment (call refresh() first).
  Vec2 force(int per_cell = 2) const;
  // Primitive state at cell (i, j) as seen from side `side` (+1 or -1).
  thinfsi::fluid::Primitive side_value(int i, int j, int side) const;

  const Band& band() const { return band_; }
  // The values of the band cells that the solver's field does not store (a block's band window
  // reaches past its halo): 4 numbers per band cell, in band order, as the field the next read
  // takes them from holds them (primitives for before_fluxes, conserved for refresh and
  // move_rod). The team that shares the band fills them before each read; cells the field
  // stores are read from the field.
  std::vector<double>& outside_values() { return outside_; }
  const Rod& rod() const { return band_.rod(); }
  std::size_t corrected_cells() const { return fixes_.size(); }
  std::size_t ghost_faces() const { return jobs_.size(); }     // face fluxes recomputed per stage
  std::size_t ghost_slopes() const { return slopes_.size(); }  // MUSCL slopes per stage
  std::size_t covered_cells() const { return covered_.size(); }
  // The ghost values (cell, side) each extrapolation solves: on a block's window those of the
  // closure of what the block reads (keep_closure), else every band cell's for its other side and
  // a covered cell's for both.
  std::size_t extrapolated_cells() const { return order_plus_.size() + order_minus_.size(); }
  std::size_t swept_cells() const { return swept_; }  // repaired by the last move_rod
  const GhostTimers& timers() const { return timers_; }
  void reset_timers() { timers_ = {}; }
  // The ghost value of band cell b for side s (after before_fluxes or refresh).
  const thinfsi::fluid::Primitive& ghost(std::size_t b, int s) const {
    return s > 0 ? gplus_[b] : gminus_[b];
  }
  // The extrapolated normal derivative d q / d psi_s of band cell b for side s (order 2; zero
  // with order 1), psi_s the distance measured towards side s.
  const thinfsi::fluid::Primitive& normal_derivative(std::size_t b, int s) const {
    return s > 0 ? dplus_[b] : dminus_[b];
  }
  const GhostOptions& options() const { return options_; }
  // Extrapolate from given real values of the band cells (exposed for the tests).
  void extrapolate_from(const std::vector<thinfsi::fluid::Primitive>& real);

 private:
  struct Upwind {                     // one ghost cell of one side's extrapolation, in causal order
    int self = -1, nx = -1, ny = -1;  // band indices of the cell and its upwind neighbours
    double wx = 0, wy = 0;            // |N_x| / dx, |N_y| / dy
  };
  struct Fix {  // a cell whose stencil needs ghost values
    int i = 0, j = 0, side = 1;
    int sub[8];   // band index to take the ghost of, or -1 for the real value: x -2,-1,+1,+2, y ...
    int face[4];  // jobs of its faces: x - 1/2, x + 1/2, y - 1/2, y + 1/2
  };
  struct FaceJob {  // one face flux from a 4-cell stencil, shared by the cells that agree on it
    int i = 0, j = 0, dir = 0, side = 1;  // first stencil cell (i, j); dir 0: x, 1: y
    int sub[4];
    int slope[2];  // slope jobs of stencil cells 1 and 2
  };
  struct SlopeJob {  // limited MUSCL slope of cell (i, j) along dir from (m, c, p), one side's view
    int i = 0, j = 0, dir = 0, side = 1;
    int sub[3];
  };
  struct UpwindTerm {  // a finished upwind neighbour of a ghost cell and its weight
    int m = -1;
    double w = 0;
  };
  void rebuild();
  // The solver's own block (the whole grid on one process): the residuals are corrected and the
  // covered and swept cells set in it alone, and the band kept in a window around it.
  CellBox own_block() const;
  // band_ around `rod` in the own block's window (band_window) or, when given, the smallest box
  // that holds it and `start`, widened until needed_window() keeps it, then rebuild(): the
  // block's ghost values are the whole band's bits, whatever window needed_window() keeps. The
  // sweeps then take the cells of the closure alone (keep_closure()).
  void place(const Rod& rod, const CellBox& start = {});
  // The window the block's reads need (band_closure.cpp); on a block's window, the cells of each
  // side's closure into closure_plus_ / closure_minus_ (empty: every cell).
  CellBox needed_window();
  // Each side's causal order cut to the cells of its closure, in the same order: the ghost
  // values of those cells are the same bits, and no other cell's is read (band_closure.cpp).
  void keep_closure();
  // The ordered upwind sweep of one side shared by both orders (src/ordered_sweep.hpp).
  template <class Solve, class Fallback>
  void ordered_sweep(int s, std::vector<thinfsi::fluid::Primitive>& g, Solve solve,
                     Fallback fallback);
  void extrapolate_side(int s, std::vector<thinfsi::fluid::Primitive>& g);
  // Order 2 (linear_extrapolation.cpp): g the values, d the normal derivatives.
  void extrapolate_side_linear(int s, std::vector<thinfsi::fluid::Primitive>& g,
                               std::vector<thinfsi::fluid::Primitive>& d);
  thinfsi::fluid::Primitive real_gradient(std::size_t b, int s, int dir) const;
  void extrapolate(int s);  // the chosen order into gplus_ or gminus_
  // Both sides from gathered_, unless it holds the bits real_ held for the ghost values there
  // now (on the same band): then they stand (ghost_fluid.cpp).
  void extrapolate_gathered();
  bool real_on(std::size_t b, int s) const {
    const BandCell& c = band_.cells()[b];
    return c.sign == s && !c.covered();
  }

  const thinfsi::fluid::Solver& solver_;
  GhostOptions options_;
  Band band_, old_band_;
  // Band cell b's four values from the field, or from outside_ where the field does not store it.
  std::array<double, 4> field_value(const thinfsi::fluid::Field4& F, std::size_t b) const;
  std::vector<thinfsi::fluid::Primitive> real_, gplus_, gminus_, dplus_, dminus_;
  std::vector<thinfsi::fluid::Primitive> gathered_;  // a gather's real values, before the test
  std::uint64_t solved_for_ = 0;  // the band build the ghost values are of (0: none)
  std::vector<double> outside_;
  std::vector<double> arc_before_;  // order 2: the arc length before each segment
  std::vector<Upwind> order_plus_, order_minus_;
  // rebuild()'s: each band cell's entry in order_plus_ / order_minus_, -1 where real on that
  // side (for needed_window(); keep_closure() cuts the orders after it)
  std::vector<int> at_plus_, at_minus_;
  std::vector<char> closure_plus_, closure_minus_;  // needed_window()'s, per band cell
  std::vector<std::pair<double, int>> sort_keys_, sort_scratch_;   // rebuild()'s, kept for reuse
  std::vector<thinfsi::fluid::Primitive> old_gplus_, old_gminus_;  // move_rod()'s, the same
  std::vector<int> sort_counts_;
  std::vector<char> done_;
  std::vector<Fix> fixes_;
  std::vector<FaceJob> jobs_;
  std::vector<thinfsi::fluid::Conserved> job_flux_;
  std::vector<SlopeJob> slopes_;
  std::vector<int> fix_of_;  // per band cell, its index in fixes_, -1 if it has none
  // correct_residual()'s: the slopes' stencils (all m, then all c, then all p; dir frame) and
  // their slopes, the faces' left and right states (storage kept between stages).
  std::vector<thinfsi::fluid::Primitive> slope_in_, face_in_;
  std::vector<thinfsi::fluid::Slopes> slope_out_;
  std::vector<int> covered_;  // band indices of covered interior cells
  std::size_t swept_ = 0;
  long moves_ = 0;  // move_rod calls, for kFreshWindow
  int tries_ = 0;   // window_tries()
  GhostTimers timers_;
};

}  // namespace thinfsi::ghost