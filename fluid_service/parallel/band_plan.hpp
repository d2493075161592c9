// Which band cells a rank of the fluid sends to which ranks and takes from which, each stage
// (MpiTeam::share_band; docs/method.md section 3, "A band per block"). No MPI here: the ranks'
// band windows come in (MpiTeam gathers them), so bench_band_windows can make and time the plans
// of every rank of a process grid on one core.
#pragma once

#include <cstddef>
#include <vector>

#include "fluid/grid.hpp"
#include "ghost/band.hpp"

namespace thinfsi::fluid_parallel {

// The blocks of a P x Q process grid: rank r = q P + p holds columns [cols[p], cols[p + 1]) of
// rows [rows[q], rows[q + 1]) (row_starts()).
class BlockLayout {
 public:
  BlockLayout(std::vector<int> cols, std::vector<int> rows);
  int np() const { return int(cols_.size()) - 1; }
  int nq() const { return int(rows_.size()) - 1; }
  // The rank that owns cell (i, j); a cell of the domain's halo belongs to the block beside it.
  int owner(int i, int j) const {
    const int p = col_block_[std::size_t(i < 0 ? 0 : i >= cols_.back() ? cols_.back() - 1 : i)];
    const int q = row_block_[std::size_t(j < 0 ? 0 : j >= rows_.back() ? rows_.back() - 1 : j)];
    return q * np() + p;
  }
  // Rank r's own cells: its block, with the domain's halo (ng cells) beyond the sides it lies on.
  thinfsi::ghost::CellBox owned(int r, int ng) const;

 private:
  std::vector<int> cols_, rows_;
  std::vector<int> col_block_, row_block_;  // p of each column, q of each row
};

// A band window's exchange: its peers (the ranks whose own cells meet the window and those whose
// windows meet its own cells), and for each, the band indices it sends (its own cells in their
// window) and takes (their cells in its window), in band order on both sides (a window's band
// lists its cells in the whole band's order), so that the counts need no message.
struct BandPlan {
  std::vector<int> peers;
  std::vector<std::vector<int>> sends, recvs;
  std::size_t sent() const;      // band cells sent, over all peers
  std::size_t received() const;  // band cells taken
};

// The values a share sends: 4 numbers of `F` for each cell of plan.sends, peer after peer, into
// `out` (resized).
void pack_sends(const BandPlan& plan, const thinfsi::ghost::Band& band,
                const thinfsi::fluid::Field4& F, std::vector<double>& out);
// The values a share took, as pack_sends() of the peers made them, peer after peer: into `F`
// where it stores the cell, else into `outside` (4 numbers a band cell, in band order; resized).
void unpack_recvs(const BandPlan& plan, const thinfsi::ghost::Band& band, const double* in,
                  thinfsi::fluid::Field4& F, std::vector<double>& outside);

// `band` is rank `rank`'s, `windows` every rank's band window (its band's window(), in rank
// order). Throws std::logic_error when a cell of the window has an owner that is not a peer
// (windows that do not belong together).
BandPlan make_band_plan(const thinfsi::ghost::Band& band, int rank, const BlockLayout& blocks,
                        int ng, const std::vector<thinfsi::ghost::CellBox>& windows);

}  // namespace thinfsi::fluid_parallel
