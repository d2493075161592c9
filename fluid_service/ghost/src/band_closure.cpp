// A band per block (docs/method.md section 3, "A band per block"): the window a process that keeps
// a block of the grid needs, so that every ghost value its block reads is the same bits as in the
// whole band. See ghost_fluid.hpp (GhostFluid::place, needed_window).
#include <algorithm>
#include <cmath>
#include <vector>

#include "ghost/ghost_fluid.hpp"

namespace thinfsi::ghost {

// The cells the block reads (its residuals' stencils, its covered and swept cells, the pressure
// samples of the points it holds: within radius + 3 cells) depend, through the ordered sweep of
// eq. (22), on their upwind neighbours along x and y, and the cells that fall back to the mean of
// their 8-neighbours on those; the band's real cells end each chain. When this closure stays in
// the window, each of its cells sees the same neighbours, in the same order (a window's band
// lists its cells in the whole band's order), with the same values as in the whole band. A chain
// runs across the band along the level set's normal, but along the rod too, up to 2 radius /
// (h sin a) cells for a rod at an angle a to the grid's axis (not at all along a segment that lies
// along an axis: tests/ghost/test_band_window.cpp), so a side the closure leaves is
// widened (its distance from the block doubled) and the window tried again; a cell that falls back
// to the side's mean over the whole band needs the whole band.
CellBox GhostFluid::needed_window() {
  const CellBox& w = band_.window();
  const thinfsi::fluid::Grid& g = band_.grid();
  const thinfsi::fluid::Extent& e = band_.extent();
  const CellBox padded{-e.ng, g.nx + e.ng, -e.ng, g.ny + e.ng};
  closure_plus_.clear(), closure_minus_.clear();  // every cell, unless a closure is found below
  if (w == padded) return w;
  if (options_.order != 1) return padded;  // the linear extrapolation's stencils: not traced
  const CellBox own = own_block();
  const int reach = int(std::ceil(band_.radius() / std::min(g.dx, g.dy))) + 3;
  const CellBox reads{own.i0 - reach, own.i1 + reach, own.j0 - reach, own.j1 + reach};
  const std::vector<BandCell>& cells = band_.cells();
  const std::size_t n = cells.size();
  bool left = false, right = false, below = false, above = false, whole = false;
  std::vector<char> done(n), fell(n);
  std::vector<int> stack, pending, still;
  for (int s : {1, -1}) {
    std::vector<char>& seen = s > 0 ? closure_plus_ : closure_minus_;
    seen.assign(n, 0);
    // The sweep's done flags without values (ordered_sweep.hpp): which cells fall back.
    const std::vector<Upwind>& order = s > 0 ? order_plus_ : order_minus_;
    for (std::size_t b = 0; b < n; ++b)
      done[b] = real_on(b, s), fell[b] = 0;
    pending.clear();
    for (const Upwind& u : order) {
      if ((u.nx >= 0 && done[std::size_t(u.nx)]) || (u.ny >= 0 && done[std::size_t(u.ny)]))
        done[std::size_t(u.self)] = 1;
      else
        pending.push_back(u.self);
    }
    for (int pass = 0; pass < 2 && !pending.empty(); ++pass) {
      still.clear();
      for (int b : pending) {
        const BandCell& c = cells[std::size_t(b)];
        bool any = false;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int m = band_.find(c.i + di, c.j + dj);
            any = any || (m >= 0 && m != b && done[std::size_t(m)]);
          }
        if (any)
          done[std::size_t(b)] = 1, fell[std::size_t(b)] = 1;
        else
          still.push_back(b);
      }
      pending.swap(still);
    }
    for (int b : pending)
      fell[std::size_t(b)] = 2;  // the side's mean over the band
    // The closure of the cells the block reads.
    auto push = [&](int m) {  // band cell m
      if (seen[std::size_t(m)] || real_on(std::size_t(m), s)) return;
      seen[std::size_t(m)] = 1;
      stack.push_back(m);
    };
    auto visit = [&](int i, int j) {
      if (!w.contains(i, j)) {
        left = left || i < w.i0, right = right || i >= w.i1;
        below = below || j < w.j0, above = above || j >= w.j1;
        return;
      }
      const int m = band_.find(i, j);
      if (m >= 0) push(m);
    };
    for (std::size_t b = 0; b < n; ++b)
      if (reads.contains(cells[b].i, cells[b].j)) push(int(b));
    const std::vector<int>& at = s > 0 ? at_plus_ : at_minus_;
    while (!stack.empty()) {
      const std::size_t b = std::size_t(stack.back());
      stack.pop_back();
      const BandCell& c = cells[b];
      const Upwind& u = order[std::size_t(at[b])];  // b is not real on s: it has its entry
      const double side = c.sign == s ? 1.0 : -1.0;
      const double gx = side * c.dir.x, gy = side * c.dir.y;  // as in rebuild()
      // the upwind neighbours rebuild() found (a band cell, so in the window), else the cell
      // itself: out of the window (which widens it) or out of the band
      if (gx != 0) u.nx >= 0 ? push(u.nx) : visit(c.i + (gx > 0 ? 1 : -1), c.j);
      if (gy != 0) u.ny >= 0 ? push(u.ny) : visit(c.i, c.j + (gy > 0 ? 1 : -1));
      whole = whole || fell[b] == 2;
      if (fell[b])
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
            if (di != 0 || dj != 0) visit(c.i + di, c.j + dj);
    }
  }
  if (whole) return padded;  // the whole band, swept whole (the next try leaves no closure)
  CellBox wider = w;
  if (left) wider.i0 = std::max(padded.i0, own.i0 - 2 * (own.i0 - w.i0));
  if (right) wider.i1 = std::min(padded.i1, own.i1 + 2 * (w.i1 - own.i1));
  if (below) wider.j0 = std::max(padded.j0, own.j0 - 2 * (own.j0 - w.j0));
  if (above) wider.j1 = std::min(padded.j1, own.j1 + 2 * (w.j1 - own.j1));
  return wider;
}

// The closure holds, with each of its cells, the upwind neighbours the sweep solves it from and,
// where it falls back, its 8-neighbours; the real cells end it. So the sweep over the closure's
// cells alone, in their order, meets each of them with the same done neighbours and the same
// values as the sweep over the whole window, and the cells the block reads are among them.
// (The pending cells of the fallback stay in their order too: they are the closure's pending
// cells of the whole sweep, in its order.) Eq. (23) is per cell. Without a closure (the whole
// grid, order 2, a window that needs the whole band) every cell stays.
void GhostFluid::keep_closure() {
  for (int s : {1, -1}) {
    const std::vector<char>& keep = s > 0 ? closure_plus_ : closure_minus_;
    if (keep.empty()) continue;
    std::vector<Upwind>& order = s > 0 ? order_plus_ : order_minus_;
    std::erase_if(order, [&](const Upwind& u) { return !keep[std::size_t(u.self)]; });
  }
}

}  // namespace thinfsi::ghost
