// The processes of one fluid service over MPI: a 2D Cartesian decomposition of the grid into
// P x Q blocks, one block per rank (docs/running.md, "Several processes"). Rank r = q P + p holds
// columns [col_start(p), col_start(p + 1)) of rows [row_start(q), row_start(q + 1)).
//
// Every rank stores its block and the block's halo only (fluid::Extent::block), and keeps its
// block current. Each RK stage exchanges the MUSCL halo in two phases, first the two halo
// columns with the neighbours left and right (over the block's rows and their halo rows), then
// the two halo rows with the neighbours below and above (over the block's columns and their halo
// columns), so that the corners come along. Each rank keeps a ghost fluid band only in a window
// around its block (ghost::GhostFluid::place) and receives the band cells of that window that
// other ranks own from them, so that it extrapolates its part of the band as the whole band
// would: into its field where it stores the cell, into the band's own values beyond its halo. A
// row's sums go from block to block along the row (fluid::Solver::continue_row_sums) and the
// rows' sums up a tree to rank 0 in a fluid::RowTree, joined on the way (GatheredSums): the same
// bits on any process grid as on one process. Snapshots and
// checkpoints gather their fields on rank 0 one at a time while they are written (gather_field).
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "band_plan.hpp"
#include "failure.hpp"
#include "team.hpp"

namespace thinfsi::fluid_parallel {

// Waits for the requests, testing and then sleeping 20 us between tests, so that a rank that
// waits gives its core up (MPI's blocking calls spin, which costs a rank sharing a core dearly).
void wait_all(int n, MPI_Request* requests);

// First row of each of `ranks` blocks of `ny` rows, and ny at the end: block r is
// [starts[r], starts[r + 1]), as even as they can be. Throws std::invalid_argument, saying how
// many ranks fit, when a block would hold fewer than `min_rows` rows. `axis` names the
// direction in the message ("y": rows, "x": columns).
std::vector<int> row_starts(int ny, int ranks, int min_rows, const char* axis = "y");

// The process grid {P, Q} for `ranks` ranks on an nx x ny grid: `given` (from --process-grid,
// {0, 0}: none) or MPI_Dims_create's most even split, its larger factor along the longer side.
std::array<int, 2> choose_process_grid(std::array<int, 2> given, int ranks, int nx, int ny);

struct Periodic {
  bool x = false, y = false;  // left-right, bottom-top
};

class MpiTeam final : public thinfsi::fluid_service::Team, public thinfsi::fluid::RowExchange {
 public:
  // `grid`: P x Q blocks (choose_process_grid); a periodic pair of sides makes the first and
  // last blocks along it neighbours.
  MpiTeam(MPI_Comm comm, int nx, int ny, std::array<int, 2> grid, Periodic periodic);
  ~MpiTeam() override;  // says on stderr what the exchanges cost this rank

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int row_begin() const override { return starts_[std::size_t(q_)]; }
  int row_end() const override { return starts_[std::size_t(q_) + 1]; }
  int col_begin() const override { return cols_[std::size_t(p_)]; }
  int col_end() const override { return cols_[std::size_t(p_) + 1]; }
  std::array<int, 2> process_grid() const { return {np_, nq_}; }
  thinfsi::fluid::RowExchange* exchange() override { return this; }
  // Also forgets the bands' exchange plans: call it on every rank after a band changes.
  void set_bands(std::vector<thinfsi::fluid_service::SharedBand> bands) override {
    bands_ = std::move(bands);
    plans_.clear();
  }
  void share_band(const thinfsi::ghost::Band& band, thinfsi::fluid::Field4& F,
                  std::vector<double>& outside) override;
  double max(double value) override;
  RowSums row_sums(const thinfsi::fluid::Solver& solver, double least,
                   std::exception_ptr failed) override;
  void broadcast(std::vector<double>& values) override;
  std::string broadcast(const std::string& text) override;
  std::vector<double> gather_field(const std::vector<double>& mine) override;
  void scatter_state(const std::array<std::vector<double>, 4>& whole,
                     thinfsi::fluid::Field4& U) override;

  void conserved(thinfsi::fluid::Field4& U) override;   // the halo rows
  void primitives(thinfsi::fluid::Field4& W) override;  // the band
  bool all_ok(bool ok) override;  // (a vote the solver does not take of this team: below)
  // A step's outcome comes to rank 0 with its row sums (row_sums), and a refused step is undone
  // on every rank with the next call (ranks.cpp): no vote after each stage.
  bool settles_after_step() const override { return true; }

  int owner(int i, int j) const override;
  std::vector<double> gather_items(const std::vector<double>& mine, const std::vector<int>& owners,
                                   int per_item, std::exception_ptr failed) override;

 private:
  // Rank 0 after a gather of outcome words (0: ok): reports the first failed rank's error.
  void settle(const std::vector<double>& words, const Failure& own, std::exception_ptr own_error);
  void exchange_columns(thinfsi::fluid::Field4& U);
  void exchange_rows(thinfsi::fluid::Field4& U);
  int rank_of(int p, int q) const { return q * np_ + p; }

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, np_ = 1, nq_ = 1, p_ = 0, q_ = 0;
  int below_ = MPI_PROC_NULL, above_ = MPI_PROC_NULL, left_ = MPI_PROC_NULL, right_ = MPI_PROC_NULL;
  std::vector<int> starts_, cols_;                         // row and column starts of the blocks
  std::optional<BlockLayout> blocks_;                      // the same, for owner() and the plans
  std::vector<thinfsi::fluid_service::SharedBand> bands_;  // every rod's, in rod order
  thinfsi::ghost::CellBox owned(int r, int ng) const {     // rank r's block and domain halo
    return blocks_->owned(r, ng);
  }
  thinfsi::ghost::CellBox stored(int r, int ng) const;  // rank r's stored interior cells
  std::vector<double> send_, recv_;
  // share_band's plan for a band: the ranks it exchanges with and the band cells for each (in
  // band order), made by plan_for() from the ranks' windows at the band's first share after
  // set_bands(), for the band of that build (Band::generation)
  struct Plan {
    const thinfsi::ghost::Band* band = nullptr;
    std::uint64_t generation = 0;
    BandPlan exchange;
  };
  const Plan& plan_for(const thinfsi::ghost::Band& band, int ng);
  std::vector<Plan> plans_;
  thinfsi::ghost::CellBox last_window_;  // the last band's, for the account at the end
  std::size_t last_cells_ = 0;
  double halo_s_ = 0, band_s_ = 0;  // wall time in the exchanges of the stages
  long stages_ = 0;
};

}  // namespace thinfsi::fluid_parallel
