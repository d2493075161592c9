// The 2D Euler finite-volume solver (docs/method.md section 1): MUSCL with characteristic limiting
// (Van Leer by default), a selectable numerical flux, the paper's midpoint RK2, CFL time step.
//
//   dU_ij/dt = L(U)_ij = (F_{i-1/2,j} - F_{i+1/2,j}) / dx + (G_{i,j-1/2} - G_{i,j+1/2}) / dy
//   U* = U^n + (dt/2) L(U^n),   U^{n+1} = U^n + dt L(U*)
//
// Results do not depend on the number of threads: every cell's residual is summed in a fixed
// order and no reduction other than max() crosses threads.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluid/boundary.hpp"
#include "fluid/fluxes.hpp"
#include "fluid/gas.hpp"
#include "fluid/grid.hpp"
#include "fluid/muscl.hpp"

namespace thinfsi::fluid {

enum class CflForm {
  kSum,  // dt = CFL / max((|u| + c)/dx + (|v| + c)/dy): the 2D-stable form (default)
  kMax,  // dt = CFL * min(dx, dy) / max(|u| + c, |v| + c): the paper's 1D-style form
};

// The time integrator of a step (docs/fluid.md "Time integrators"), in the Shu-Osher form
// U^(k) = a U^n + b (U^(k-1) + c dt L(U^(k-1))).
enum class TimeIntegrator {
  kMidpointRK2,  // the paper's: U* = U^n + (dt/2) L(U^n), U^{n+1} = U^n + dt L(U*) (default)
  kSspRK2,       // Heun: U1 = U^n + dt L(U^n), U^{n+1} = (U^n + U1 + dt L(U1)) / 2
  kSspRK3,       // Shu-Osher: U1 as above, U2 = 3/4 U^n + 1/4 (U1 + dt L(U1)),
                 // U^{n+1} = 1/3 U^n + 2/3 (U2 + dt L(U2)); three sweeps a step
};

struct SolverOptions {
  FluxKind flux = flux_kind<RoeFlux>;
  // 20 % below the largest CFL at which every flux stayed clean in the survey of docs/fluid.md
  // "Time step" (sum form); the paper's cases set theirs (0.5 sum, 0.4 max) in their case files.
  double cfl = 0.8;
  CflForm cfl_form = CflForm::kSum;
  int threads = 0;  // 0: all the cores OpenMP offers
  TimeIntegrator time_integrator = TimeIntegrator::kMidpointRK2;
  Limiter limiter = Limiter::kVanLeer;  // of the characteristic slopes (fluid/muscl.hpp)
};

// "midpoint_rk2", "ssp_rk2", "ssp_rk3"; throws std::invalid_argument naming the choices.
TimeIntegrator parse_time_integrator(const std::string& name);
const char* time_integrator_name(TimeIntegrator t);
// "van_leer", "mc", "koren"; throws std::invalid_argument naming the choices.
Limiter parse_limiter(const std::string& name);
const char* limiter_name(Limiter l);

// Raised when a stage produces a negative density or pressure or a non-finite value.
class NonPhysicalState : public std::runtime_error {
 public:
  NonPhysicalState(const std::string& what, int i, int j, double t, long step, int stage = 0)
      : std::runtime_error(what), i_(i), j_(j), t_(t), step_(step), stage_(stage) {}
  int i() const { return i_; }
  int j() const { return j_; }
  double time() const { return t_; }
  long step() const { return step_; }
  int stage() const { return stage_; }  // the RK stage (1, 2, ...), or 0: the initial state

 private:
  int i_, j_;
  double t_;
  long step_;
  int stage_;
};

// Hook for an immersed thin boundary (the ghost fluid method of docs/method.md section 3). The
// solver calls it in every RK stage; without a hook the solver is the plain Euler solver.
class StageHook {
 public:
  virtual ~StageHook() = default;
  // After the primitive field W (interior and halo) of the stage is known, before any flux.
  virtual void before_fluxes(const Grid& grid, const Field4& W) = 0;
  // After the standard residual R = L(U) of the stage is computed from W. The hook may replace
  // entries of R (e.g. cells whose stencil crosses the rod, cells covered by the rod).
  virtual void correct_residual(const Grid& grid, const Field4& W, Field4& R) = 0;
  // After the stage update U = U0 + c dt R. The hook may overwrite cells it owns (covered cells).
  virtual void after_update(const Grid& grid, Field4& U) { (void)grid, (void)U; }
};

namespace detail {
struct StageUpdate;  // the row update fused into a stage's sweep (solver.cpp)
}

// Hook for a decomposition of the grid into blocks, one per process (fluid_service/parallel/).
// Each process keeps only its own block, rows [row_begin, row_end) of columns
// [col_begin, col_end), current (and stores only that block and its halo when the solver was
// made with that storage); the hook brings in what the stencil reads from others.
class RowExchange {
 public:
  virtual ~RowExchange() = default;
  // After the domain's halo is filled, before the primitives: the halo rows of this block.
  virtual void conserved(Field4& U) = 0;
  // After the primitives of the stage, before the stage hook sees them.
  virtual void primitives(Field4& W) = 0;
  // Whether every block's update stayed physical (this block's answer: `ok`).
  virtual bool all_ok(bool ok) = 0;
  // True: the blocks do not vote after each stage. A block whose stage fails goes on to the end
  // of the step, so that the next stages' exchanges stay in step (its values are used by no
  // result), then restores its own state and throws its first failure; the caller learns whether
  // any block failed and then has every block undo the step (Solver::undo_step).
  virtual bool settles_after_step() const { return false; }
};

// Raised on a block whose own rows are physical when another block's are not.
class NonPhysicalElsewhere : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Solver {
 public:
  Solver(const Grid& grid, const Gas& gas, const Boundaries& bc, const SolverOptions& options);
  // A solver that stores only the block of `storage` (Extent::block of this grid) and its halo:
  // a process of a decomposed grid, which then calls set_block with that block. state() and
  // primitive() hold the stored cells only; the solver keeps the block's cells (rows and columns
  // below) from the start.
  Solver(const Grid& grid, const Gas& gas, const Boundaries& bc, const SolverOptions& options,
         const Extent& storage);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Sets every interior cell from a primitive state at its center.
  void set_initial(const std::function<Primitive(double x, double y)>& w0);

  double stable_dt() const;  // CFL time step of the current state
  void step(
      double dt);  // one step of the time integrator; throws NonPhysicalState, state unchanged
  // Back to the state before the last step (a block whose own step was fine while another's
  // failed, RowExchange::settles_after_step); nothing when the last step changed nothing (it
  // failed on its argument) or was undone already.
  void undo_step();
  void set_stage_hook(StageHook* hook) { hook_ = hook; }  // not owned; nullptr removes it
  // Own rows [row_begin, row_end) only: every update, check, CFL rate and row sum below covers
  // them (the default is the whole grid); `exchange` (not owned) fills the rest each stage. A
  // solver that stores a block takes that block only (std::invalid_argument otherwise).
  void set_rows(int row_begin, int row_end, RowExchange* exchange);
  // The same for a block of rows and columns [col_begin, col_end).
  void set_block(int row_begin, int row_end, int col_begin, int col_end, RowExchange* exchange);
  int row_begin() const { return row_begin_; }
  int row_end() const { return row_end_; }
  int col_begin() const { return col_begin_; }
  int col_end() const { return col_end_; }

  const Grid& grid() const { return grid_; }
  const Gas& gas() const { return gas_; }
  const Boundaries& boundaries() const { return bc_; }
  const SolverOptions& options() const { return options_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double last_dt() const { return last_dt_; }  // of the last step taken (0 before the first)
  void set_time(double t, long steps) { t_ = t, steps_ = steps; }

  Field4& state() { return U_; }  // conserved variables, interior and halo
  const Field4& state() const { return U_; }
  Primitive primitive(int i, int j) const { return to_primitive(U_.cons(i, j), gas_); }
  Conserved totals() const;  // sum over interior cells of U * dx * dy
  // The sums of totals() and last_relative_change() per own row, before they are added in row
  // order: a decomposed run adds every block's rows in the same order (the same bits).
  std::vector<Conserved> row_totals() const;
  std::vector<std::array<double, 2>> row_changes() const;  // sum |change|, sum rho^n
  // Boundary outflow of the last stage's fluxes per own row (4 numbers a row, row_begin first).
  std::vector<double> row_outflow() const;
  // The sums of row_totals(), row_changes() and row_outflow() of a block of columns, continued
  // left to right across the blocks of the same rows: `acc` holds kRowSums numbers per own row,
  // the state the block to the left handed on (zeros for the leftmost). The block at the right
  // side then holds, per row, the same bits as the three functions on the whole grid
  // (finish_row_sums). `right` is the right side's flux of rows 0 and ny - 1 (4 numbers each,
  // right_edge_fluxes()), read by the leftmost block only.
  static constexpr int kRowSums = 12;
  void continue_row_sums(std::vector<double>& acc, const std::vector<double>& right) const;
  // On the block at the right side: per own row 4 totals, 2 changes, 4 outflows (the layout of
  // row_totals, row_changes and row_outflow side by side).
  std::vector<double> finish_row_sums(const std::vector<double>& acc) const;
  std::vector<double> right_edge_fluxes() const;  // the x-face flux at x = nx of rows 0, ny - 1
  // Relative change of the density over the last step, sum |rho^{n+1} - rho^n| / sum rho^n
  // (0 before the first step): a cheap measure of how far from steady the flow is.
  double last_relative_change() const;
  // What flowed out through the domain's boundary faces during the last step (mass, momentum,
  // energy per unit span; negative: inflow). With totals() it closes the balance
  // totals(n+1) = totals(n) - last_boundary_outflow(), to round-off when nothing else acts.
  const Conserved& last_boundary_outflow() const { return last_boundary_outflow_; }

  // The numerical flux of this solver's kind across an x-normal face, for code that works
  // cell by cell near a boundary (the ghost fluid band). For a y face swap u and v around it.
  Conserved face_flux(const Primitive& left, const Primitive& right) const;
  // The limited slopes of cell c toward its two faces from its neighbours m and p (x frame),
  // this solver's limiter (the same two for a one-sided limiter).
  Slopes limited_slopes(const Primitive& m, const Primitive& c, const Primitive& p) const;
  // The same for n faces or cells at once, as vector loops with the same bits as one call each:
  // out[k] = face_flux(left[k], right[k]); out[k] = limited_slopes(m[k], c[k], p[k]).
  void face_fluxes(const Primitive* left, const Primitive* right, Conserved* out,
                   std::size_t n) const;
  void limited_slopes(const Primitive* m, const Primitive* c, const Primitive* p, Slopes* out,
                      std::size_t n) const;
  // Residual of one face direction from a 4-cell stencil (s0, s1 | s2, s3) in the x frame.
  Conserved stencil_flux(const Primitive& s0, const Primitive& s1, const Primitive& s2,
                         const Primitive& s3) const;

 private:
  // Fills the halo of U first. With `fused`, updates each row as soon as its residual is known
  // (R is not written) and returns whether every updated cell is physical; else returns true.
  bool compute_residual(Field4& U, Field4& R, const detail::StageUpdate* fused);
  // U = U0 + c_dt R (b == 0) or U = a U0 + b (U + c_dt R); false if some cell went non-physical
  // (check_state() then names it). With `save`, U0 is U itself: each row of U is copied into
  // *save first, then updated.
  bool update(const Field4& U0, const Field4& R, double c_dt, double a, double b, Field4& U,
              Field4* save = nullptr);
  // `advanced`: the clock already counts the step (its last stage).
  void check_state(const Field4& U, int stage, bool advanced = false) const;

  struct Impl;
  Grid grid_;
  Gas gas_;
  Boundaries bc_;
  SolverOptions options_;
  Field4 U_, U0_, W_, R_;  // R_: empty until a stage hook needs it
  StageHook* hook_ = nullptr;
  RowExchange* exchange_ = nullptr;
  int row_begin_ = 0, row_end_ = 0, col_begin_ = 0, col_end_ = 0;
  std::vector<double> boundary_rows_;  // per row: boundary outflow of the last stage's fluxes
  // For a block of columns: per row the x-face fluxes at col_begin and col_end (8 numbers), and
  // the bottom face fluxes of row 0 and the top ones of row ny - 1 (4 numbers a column).
  std::vector<double> edge_rows_, bottom_faces_, top_faces_;
  Conserved last_boundary_outflow_;
  double t_ = 0, last_dt_ = 0;
  long steps_ = 0;
  // The clock at the last step's start; U^n itself is in U0_ (undo_step, restore_step_start).
  struct StepStart {
    double t = 0, last_dt = 0;
    long steps = 0;
    Conserved outflow;
    bool valid = false;  // the last step changed the state and is not undone
  } start_;
  void restore_step_start();  // U^n and the clock back; nothing left to undo
  std::unique_ptr<Impl> impl_;
};

}  // namespace thinfsi::fluid