// The processes that share one fluid service, as CoupledFluid sees them: no MPI here
// (fluid_service/parallel/ implements it over MPI). Each process stores only its block of rows
// and columns and the block's halo, and keeps the block current (fluid::Solver::set_block);
// each process keeps a ghost fluid band in its block's window only (ghost::band_window) and
// takes the window's band cells that others own from them (into the field where it stores
// them, into the band's own values beyond: ghost::GhostFluid::outside_values). Every sum over the
// grid is the same chain of additions as on one process (a row's sum handed on from block to block
// along the row, then the rows added in the fixed pairwise tree of fluid::RowTree), so every
// number is the same bits whatever the process grid.
#pragma once

#include <array>
#include <exception>
#include <string>
#include <vector>

#include "fluid/solver.hpp"
#include "ghost/band.hpp"

namespace thinfsi::fluid_service {

// A band and the values of its cells that the field does not store (4 per band cell).
struct SharedBand {
  const thinfsi::ghost::Band* band = nullptr;
  std::vector<double>* outside = nullptr;
};

class Team {
 public:
  virtual ~Team() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // This process's rows [row_begin, row_end) and columns [col_begin, col_end), and the exchange
  // the solver calls every stage.
  virtual int row_begin() const = 0;
  virtual int row_end() const = 0;
  virtual int col_begin() const = 0;
  virtual int col_end() const = 0;
  virtual thinfsi::fluid::RowExchange* exchange() = 0;
  // The bands (one per rod; empty: none) whose cells in each process's window the exchange brings
  // up to date each stage, and the same for one band and a field now.
  virtual void set_bands(std::vector<SharedBand> bands) = 0;
  virtual void share_band(const thinfsi::ghost::Band& band, thinfsi::fluid::Field4& F,
                          std::vector<double>& outside) = 0;
  // The largest of every process's `value`.
  virtual double max(double value) = 0;
  // The two gathers to rank 0 below also carry each process's outcome of the call so far:
  // `failed`, its error (null: none). A process that failed still takes part, and rank 0 then
  // throws the error of the first process that failed (its own as it is, another's as "fluid
  // rank R of N: ..."), so that a call which ends in one needs no agreement of its own; the
  // other processes return.
  //
  // On rank 0, the grid's sums of the solver's row totals (4), changes (2) and outflow (4), the
  // rows added in a fluid::RowTree: the same bits as fluid::Solver::totals (before the cell
  // volume), the two sums of last_relative_change and last_boundary_outflow (before dt) on one
  // process; and the smallest of every process's `least`, which rides up with the sums (the
  // step's dt_CFL then needs no reduction of its own). The other processes get none.
  struct RowSums {
    std::vector<double> sums;  // 10 numbers on rank 0
    double least = 0;
  };
  virtual RowSums row_sums(const thinfsi::fluid::Solver& solver, double least,
                           std::exception_ptr failed) = 0;
  // Rank 0's values on every process (the size too).
  virtual void broadcast(std::vector<double>& values) = 0;
  virtual std::string broadcast(const std::string& text) = 0;
  // On rank 0, one number of every interior cell of the grid, row-major with x fastest (nx * ny
  // numbers), from each process's `mine`: its own block's cells, row-major (the others get none).
  virtual std::vector<double> gather_field(const std::vector<double>& mine) = 0;
  // The inverse: every process's stored interior cells of U (its block and the interior cells of
  // its halo) from rank 0's `whole` (row-major as above; the other processes pass none).
  virtual void scatter_state(const std::array<std::vector<double>, 4>& whole,
                             thinfsi::fluid::Field4& U) = 0;
  // The process whose block holds cell (i, j) (clamped to the grid).
  virtual int owner(int i, int j) const = 0;
  // On rank 0, `per_item` numbers for each item in item order, item k from process owners[k]:
  // `mine` holds this process's items' numbers in item order (the other processes get none).
  // A process that failed gives its error and no items (rank 0's owners are the ones used).
  virtual std::vector<double> gather_items(const std::vector<double>& mine,
                                           const std::vector<int>& owners, int per_item,
                                           std::exception_ptr failed) = 0;
};

}  // namespace thinfsi::fluid_service
