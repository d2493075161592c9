// Several rods in one flow (several_rods.hpp).
#include "ghost/several_rods.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

namespace thinfsi::ghost {

namespace {

bool same_points(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](Vec2 p, Vec2 q) { return p.x == q.x && p.y == q.y; });
}

bool same_rod(const Rod& a, const Rod& b) {
  return same_points(a.points, b.points) && same_points(a.velocity, b.velocity) &&
         a.thickness == b.thickness;
}

}  // namespace

double rod_distance(const Rod& a, const Rod& b) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.segments(); ++i)
    for (std::size_t j = 0; j < b.segments(); ++j)
      d = std::min(d, segment_distance(a.points[i], a.points[i + 1], b.points[j], b.points[j + 1]));
  return d;
}

GhostFluids::GhostFluids(const thinfsi::fluid::Solver& solver, GhostOptions options)
    : solver_(solver), options_(options) {}

// Refuses rod k at `rod` when its band would share a cell with another rod's band. Both bands
// are taken whole, so that each process of a decomposed grid, whose bands are its block's windows
// of them, refuses the same rods with the same message (a process that refused alone would leave
// the others waiting on it). A band cell's centre lies within its radius of the centerline, so
// rods farther apart than the two radii share none: the bands are built only for rods closer.
void GhostFluids::check_apart(std::size_t k, const Rod& rod) const {
  if (rods_.empty() || (rods_.size() == 1 && k == 0)) return;  // one rod: nothing to check
  const thinfsi::fluid::Grid& g = solver_.grid();
  const thinfsi::fluid::Extent& ext = solver_.state().ext;
  const double h = std::max(g.dx, g.dy);
  std::optional<Band> probe;
  for (std::size_t m = 0; m < rods_.size(); ++m) {
    if (m == k) continue;
    const Band& kept = rods_[m]->band();
    const double need = 0.5 * (rod.thickness + kept.rod().thickness) + 2 * options_.band_cells * h;
    if (rod_distance(rod, kept.rod()) > need * (1 + 1e-9)) continue;
    if (!probe) probe.emplace().build(g, ext, rod, options_.band_cells);
    Band whole;
    const Band* other = &kept;
    if (!(kept.window() == CellBox{-ext.ng, g.nx + ext.ng, -ext.ng, g.ny + ext.ng})) {
      whole.build(g, ext, kept.rod(), options_.band_cells);
      other = &whole;
    }
    for (const BandCell& c : probe->cells()) {
      if (other->find(c.i, c.j) < 0) continue;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "rods %zu and %zu come too close for the ghost fluid: %.6g m apart, their "
                    "bands (h_s / 2 + %g cells round each centerline) share cell (%d, %d) at "
                    "(%.6g, %.6g). Each rod's ghost values are built in its own band, so two rods "
                    "need more than %.6g m between them on this grid; place them farther apart or "
                    "refine the grid (the flow is unchanged)",
                    std::min(k, m), std::max(k, m), rod_distance(rod, kept.rod()),
                    options_.band_cells, c.i, c.j, g.xc(c.i), g.yc(c.j), need);
      throw BandsOverlap(buf);
    }
  }
}

bool GhostFluids::set_rod(std::size_t k, const Rod& rod, thinfsi::fluid::Field4& U) {
  if (k > rods_.size())
    throw std::out_of_range("rod " + std::to_string(k) + " given, but the fluid has " +
                            std::to_string(rods_.size()) + " rods: the next new one is rod " +
                            std::to_string(rods_.size()));
  if (k < rods_.size() && same_rod(rod, rods_[k]->rod())) return false;
  check_apart(k, rod);
  if (k == rods_.size()) {
    rods_.push_back(std::make_unique<GhostFluid>(solver_, rod, options_));
  } else {
    rods_[k]->move_rod(rod, U);
  }
  return true;
}

void GhostFluids::refresh(const thinfsi::fluid::Field4& U) {
  for (auto& r : rods_)
    r->refresh(U);
}

void GhostFluids::before_fluxes(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Field4& W) {
  for (auto& r : rods_)
    r->before_fluxes(grid, W);
}

void GhostFluids::correct_residual(const thinfsi::fluid::Grid& grid,
                                   const thinfsi::fluid::Field4& W, thinfsi::fluid::Field4& R) {
  for (auto& r : rods_)
    r->correct_residual(grid, W, R);
}

void GhostFluids::after_update(const thinfsi::fluid::Grid& grid, thinfsi::fluid::Field4& U) {
  for (auto& r : rods_)
    r->after_update(grid, U);
}

}  // namespace thinfsi::ghost
