#include "band_plan.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace thinfsi::fluid_parallel {

using thinfsi::ghost::CellBox;

BlockLayout::BlockLayout(std::vector<int> cols, std::vector<int> rows)
    : cols_(std::move(cols)), rows_(std::move(rows)) {
  col_block_.resize(std::size_t(cols_.back())), row_block_.resize(std::size_t(rows_.back()));
  for (int p = 0; p < np(); ++p)
    for (int i = cols_[std::size_t(p)]; i < cols_[std::size_t(p) + 1]; ++i)
      col_block_[std::size_t(i)] = p;
  for (int q = 0; q < nq(); ++q)
    for (int j = rows_[std::size_t(q)]; j < rows_[std::size_t(q) + 1]; ++j)
      row_block_[std::size_t(j)] = q;
}

CellBox BlockLayout::owned(int r, int ng) const {
  const int p = r % np(), q = r / np();
  return {cols_[std::size_t(p)] - (p == 0 ? ng : 0),
          cols_[std::size_t(p) + 1] + (p == np() - 1 ? ng : 0),
          rows_[std::size_t(q)] - (q == 0 ? ng : 0),
          rows_[std::size_t(q) + 1] + (q == nq() - 1 ? ng : 0)};
}

std::size_t BandPlan::sent() const {
  std::size_t n = 0;
  for (const std::vector<int>& s : sends)
    n += s.size();
  return n;
}

std::size_t BandPlan::received() const {
  std::size_t n = 0;
  for (const std::vector<int>& r : recvs)
    n += r.size();
  return n;
}

void pack_sends(const BandPlan& plan, const thinfsi::ghost::Band& band,
                const thinfsi::fluid::Field4& F, std::vector<double>& out) {
  const std::vector<thinfsi::ghost::BandCell>& cells = band.cells();
  out.resize(4 * plan.sent());
  double* o = out.data();
  for (const std::vector<int>& list : plan.sends)
    for (int b : list) {
      const std::size_t at = F.ext.idx(cells[std::size_t(b)].i, cells[std::size_t(b)].j);
      for (int v = 0; v < 4; ++v)
        *o++ = F[v][at];
    }
}

void unpack_recvs(const BandPlan& plan, const thinfsi::ghost::Band& band, const double* in,
                  thinfsi::fluid::Field4& F, std::vector<double>& outside) {
  const std::vector<thinfsi::ghost::BandCell>& cells = band.cells();
  outside.resize(4 * cells.size());
  for (const std::vector<int>& list : plan.recvs)
    for (int b : list) {
      const thinfsi::ghost::BandCell& c = cells[std::size_t(b)];
      if (!F.ext.stores(c.i, c.j)) {  // beyond the halo: into the band's own values
        std::copy_n(in, 4, outside.data() + 4 * std::size_t(b));
        in += 4;
        continue;
      }
      const std::size_t at = F.ext.idx(c.i, c.j);
      for (int v = 0; v < 4; ++v)
        F[v][at] = *in++;
    }
}

BandPlan make_band_plan(const thinfsi::ghost::Band& band, int rank, const BlockLayout& blocks,
                        int ng, const std::vector<CellBox>& windows) {
  const CellBox& mine = band.window();
  const CellBox own = blocks.owned(rank, ng);
  BandPlan plan;
  std::vector<CellBox> theirs;
  std::vector<int> peer_of(windows.size(), -1);
  for (int r = 0; r < int(windows.size()); ++r) {
    if (r == rank || (!blocks.owned(r, ng).meets(mine) && !windows[std::size_t(r)].meets(own)))
      continue;
    peer_of[std::size_t(r)] = int(plan.peers.size());
    plan.peers.push_back(r);
    theirs.push_back(windows[std::size_t(r)]);
  }
  const std::size_t n = plan.peers.size();
  plan.sends.assign(n, {}), plan.recvs.assign(n, {});
  const std::vector<thinfsi::ghost::BandCell>& cells = band.cells();
  for (std::size_t b = 0; b < cells.size(); ++b) {
    const thinfsi::ghost::BandCell& c = cells[b];
    const int r = blocks.owner(c.i, c.j);
    if (r != rank) {
      const int k = peer_of[std::size_t(r)];
      if (k < 0)
        throw std::logic_error("share_band: cell (" + std::to_string(c.i) + ", " +
                               std::to_string(c.j) + ") of rank " + std::to_string(rank) +
                               "'s band window has owner " + std::to_string(r) +
                               ", which is not among its peers");
      plan.recvs[std::size_t(k)].push_back(int(b));
      continue;
    }
    for (std::size_t k = 0; k < n; ++k)
      if (theirs[k].contains(c.i, c.j)) plan.sends[k].push_back(int(b));
  }
  return plan;
}

}  // namespace thinfsi::fluid_parallel
