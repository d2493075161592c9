// Narrow band construction and same-side tests (docs/method.md 3, eqs. 24-25).
#include "ghost/band.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace thinfsi::ghost {

double closest_parameter(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  return std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
}

namespace {
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const double s = closest_parameter(p, a, b);
  return norm(p - (a + s * (b - a)));
}
int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double o = cross(b - a, c - a);
  return (o > 0) - (o < 0);
}
}  // namespace

double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  const int o1 = orient(a0, a1, b0), o2 = orient(a0, a1, b1);
  const int o3 = orient(b0, b1, a0), o4 = orient(b0, b1, a1);
  if (o1 * o2 < 0 && o3 * o4 < 0) return 0.0;  // proper intersection
  return std::min({point_segment_distance(a0, b0, b1), point_segment_distance(a1, b0, b1),
                   point_segment_distance(b0, a0, a1), point_segment_distance(b1, a0, a1)});
}

CellBox band_window(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext,
                    double radius, const CellBox& block) {
  const CellBox padded{-ext.ng, grid.nx + ext.ng, -ext.ng, grid.ny + ext.ng};
  if (block == CellBox{0, grid.nx, 0, grid.ny}) return padded;
  const int m = int(std::ceil(3 * radius / std::min(grid.dx, grid.dy))) + 5;
  return {std::max(padded.i0, block.i0 - m), std::min(padded.i1, block.i1 + m),
          std::max(padded.j0, block.j0 - m), std::min(padded.j1, block.j1 + m)};
}

void Band::build(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext,
                 const Rod& rod, double width_cells) {
  build(grid, ext, rod, width_cells, CellBox{-ext.ng, grid.nx + ext.ng, -ext.ng, grid.ny + ext.ng});
}

void Band::build(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext,
                 const Rod& rod, double width_cells, const CellBox& window) {
  rod.check();
  const CellBox padded{-ext.ng, grid.nx + ext.ng, -ext.ng, grid.ny + ext.ng};
  const CellBox clipped{std::max(padded.i0, window.i0), std::min(padded.i1, window.i1),
                        std::max(padded.j0, window.j0), std::min(padded.j1, window.j1)};
  const double r = 0.5 * rod.thickness + width_cells * std::max(grid.dx, grid.dy);
  // The map covers the cells of the window that can be in the band: a band cell's centre lies
  // within r of the centerline, so inside the rod's bounding box widened by r (and a cell for
  // the rounding). A block's band costs that, not its window: a block much wider than the rod
  // (the blocks of 2 x 512 ranks are 3677 columns wide) keeps a map of the rod's width.
  CellBox map = clipped;
  {
    double x0 = rod.points[0].x, x1 = x0, y0 = rod.points[0].y, y1 = y0;
    for (const Vec2& v : rod.points)
      x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y),
      y1 = std::max(y1, v.y);
    // (in doubles first: a rod far outside the grid has indices no int holds)
    const auto cell = [](double v, const CellBox& b, bool along_x) {
      return int(std::clamp(v, double(along_x ? b.i0 : b.j0), double(along_x ? b.i1 : b.j1)));
    };
    map.i0 = cell(std::floor((x0 - r - grid.x0) / grid.dx) - 1, clipped, true);
    map.i1 = std::max(map.i0, cell(std::ceil((x1 + r - grid.x0) / grid.dx) + 1, clipped, true));
    map.j0 = cell(std::floor((y0 - r - grid.y0) / grid.dy) - 1, clipped, false);
    map.j1 = std::max(map.j0, cell(std::ceil((y1 + r - grid.y0) / grid.dy) + 1, clipped, false));
  }
  // index_ is -1 but at the last build's cells: those are reset (by the last map), and a larger
  // map's new slots come as -1, so no build sets the whole map again.
  const std::size_t area = std::size_t(map.i1 - map.i0) * std::size_t(map.j1 - map.j0);
  for (const BandCell& c : cells_)
    index_[slot_of(c.i, c.j)] = -1;
  index_.resize(area, -1);
  map_ = map;
  cells_.clear();
  grid_ = grid, ext_ = ext, rod_ = rod;
  radius_ = r;
  visited_ = 0;
  static std::atomic<std::uint64_t> builds{0};
  generation_ = ++builds;
  window_ = clipped;
  const int ilo = window_.i0, ihi = window_.i1 - 1, jlo = window_.j0, jhi = window_.j1 - 1;
  normals_.resize(rod.segments());  // each segment's, once (visit() takes one per cell)
  for (std::size_t k = 0; k < rod.segments(); ++k)
    normals_[k] = rod.normal(k);
  for (std::size_t k = 0; k < rod.segments(); ++k) {
    const Vec2 a = rod.points[k], b = rod.points[k + 1];
    const bool by_columns = std::abs(b.x - a.x) >= std::abs(b.y - a.y);
    // Walk the long direction; in each column (row) the capsule spans the segment's range over
    // [centre - r, centre + r] of the long coordinate, widened by r.
    const double a_l = by_columns ? a.x : a.y, b_l = by_columns ? b.x : b.y;
    const double a_c = by_columns ? a.y : a.x, b_c = by_columns ? b.y : b.x;
    const double o_l = by_columns ? grid.x0 : grid.y0, o_c = by_columns ? grid.y0 : grid.x0;
    const double h_l = by_columns ? grid.dx : grid.dy, h_c = by_columns ? grid.dy : grid.dx;
    const int lo_l = by_columns ? ilo : jlo, hi_l = by_columns ? ihi : jhi;
    const int lo_c = by_columns ? jlo : ilo, hi_c = by_columns ? jhi : ihi;
    const double lmin = std::min(a_l, b_l), lmax = std::max(a_l, b_l);
    const int m0 = std::max(lo_l, int(std::ceil((lmin - r - o_l) / h_l - 0.5)));
    const int m1 = std::min(hi_l, int(std::floor((lmax + r - o_l) / h_l - 0.5)));
    for (int m = m0; m <= m1; ++m) {
      const double xc = o_l + (m + 0.5) * h_l;
      const double x0 = std::max(lmin, xc - r), x1 = std::min(lmax, xc + r);
      double c0, c1;
      if (x0 > x1) {  // only an end cap reaches this column
        const double e = xc < lmin ? (a_l < b_l ? a_c : b_c) : (a_l < b_l ? b_c : a_c);
        c0 = c1 = e;
      } else if (lmax > lmin) {
        const double y0 = a_c + (b_c - a_c) * (x0 - a_l) / (b_l - a_l);
        const double y1 = a_c + (b_c - a_c) * (x1 - a_l) / (b_l - a_l);
        c0 = std::min(y0, y1), c1 = std::max(y0, y1);
      } else {
        c0 = std::min(a_c, b_c), c1 = std::max(a_c, b_c);
      }
      const int n0 = std::max(lo_c, int(std::ceil((c0 - r - o_c) / h_c - 0.5)));
      const int n1 = std::min(hi_c, int(std::floor((c1 + r - o_c) / h_c - 0.5)));
      for (int n = n0; n <= n1; ++n) {
        if (by_columns)
          visit(m, n, k);
        else
          visit(n, m, k);
      }
    }
  }
}

void Band::visit(int i, int j, std::size_t seg) {
  ++visited_;
  const Vec2 p{grid_.xc(i), grid_.yc(j)};
  const Vec2 a = rod_.points[seg], b = rod_.points[seg + 1];
  const double s = closest_parameter(p, a, b);
  const Vec2 cp = a + s * (b - a);
  const Vec2 d = p - cp;
  const double dist = norm(d);
  if (dist > radius_) return;
  int& slot = index_[slot_of(i, j)];
  if (slot >= 0 && !(dist < cells_[std::size_t(slot)].dist)) return;
  if (slot < 0) {
    slot = int(cells_.size());
    cells_.emplace_back();
  }
  BandCell& c = cells_[std::size_t(slot)];
  const Vec2 n = normals_[seg];
  c.i = i, c.j = j, c.dist = dist, c.phi = dist - 0.5 * rod_.thickness;
  c.sign = dot(d, n) >= 0 ? 1 : -1;  // eq. (25)
  c.seg = int(seg), c.s = s, c.cp = cp;
  const double tiny = 1e-12 * std::max(grid_.dx, grid_.dy);
  c.dir = dist > tiny ? (1.0 / dist) * d : n;
}

bool Band::crosses(Vec2 a, Vec2 b) const {
  const double hr = 0.5 * rod_.thickness;
  for (std::size_t k = 0; k < rod_.segments(); ++k)
    if (segment_distance(a, b, rod_.points[k], rod_.points[k + 1]) <= hr) return true;
  return false;
}

bool Band::crosses_near(Vec2 a, Vec2 b, int seg_a, int seg_b) const {
  const double hr = 0.5 * rod_.thickness;
  // Two segments are at least as far apart as their bounding boxes along x and along y, so a
  // segment whose box is farther than h_s / 2 from a-b's cannot reach it: skipped before the
  // distance. (The margin covers the rounding of segment_distance, about 1e-16 relative, so
  // the answer is the distance test's own.)
  const double reach = hr * (1 + 1e-9);
  const double ax0 = std::min(a.x, b.x), ax1 = std::max(a.x, b.x);
  const double ay0 = std::min(a.y, b.y), ay1 = std::max(a.y, b.y);
  const int last = int(rod_.segments()) - 1;
  const int k0 = std::max(0, std::min(seg_a, seg_b) - 2);
  const int k1 = std::min(last, std::max(seg_a, seg_b) + 2);
  for (int k = k0; k <= k1; ++k) {
    const Vec2 p = rod_.points[std::size_t(k)], q = rod_.points[std::size_t(k) + 1];
    if (std::min(p.x, q.x) - ax1 > reach || ax0 - std::max(p.x, q.x) > reach ||
        std::min(p.y, q.y) - ay1 > reach || ay0 - std::max(p.y, q.y) > reach)
      continue;
    if (segment_distance(a, b, p, q) <= hr) return true;
  }
  return false;
}

bool Band::same_side(int i0, int j0, int i1, int j1) const {
  const int b0 = find(i0, j0), b1 = find(i1, j1);
  if (b0 < 0 || b1 < 0) return true;
  const BandCell &c0 = cells_[std::size_t(b0)], &c1 = cells_[std::size_t(b1)];
  return !crosses_near({grid_.xc(i0), grid_.yc(j0)}, {grid_.xc(i1), grid_.yc(j1)}, c0.seg, c1.seg);
}

}  // namespace thinfsi::ghost