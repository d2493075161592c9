// Tip treatment of the load (GhostOptions::tip_cells, docs/method.md section 3, "Tip treatment of
// the load"). The waves that start at a sharp tip (the leading edge's shock and fan) are captured
// over a number of cells fixed by the scheme, so the face pressures sampled within those cells of
// the tip are off by O(1) over O(h) of the rod: an O(h) error of the integrated load whatever the
// order of the ghost values. Along each face, though, the exact pressure is smooth up to the tip
// (the waves leave the tip at an angle to the face). So within a window of arc length
//   a = min(w h, L / 4),  w = tip_cells n^p + tip_growth_cells log2(n),  n = max(1, L / (50 h))
// from a tip (L the rod's length; p = tip_growth_power) each face takes the straight line fitted,
// by least squares, to its pressures at kFitPoints points equally spaced over [a, 2 a] from that
// tip: a one-sided linear reconstruction along the face, whose own error is O(a^3) in the load.
// The tip's smearing is the same function of the distance in cells on every grid, with a tail
// that falls like a power q = 2-3 of the cells (docs/validation.md, "The tip's place in its cell,
// and a window that grows as the square root of its cells"), so the fit leaves of it
// O(h w^(1-q)) in the load; the default p = 1/2 (kTipGrowthPower) balances that against O(a^3):
// orders (q + 1) / 2 and 3 / 2.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "ghost/ghost_fluid.hpp"

namespace thinfsi::ghost {
namespace {

constexpr int kFitPoints = 5;

struct ArcPoint {  // the centerline point at an arc length: position and segment normal
  Vec2 x, n;
};

ArcPoint point_at_arc(const Rod& rod, double arc) {
  std::size_t k = 0;
  for (; k + 1 < rod.segments(); ++k) {
    const double len = norm(rod.points[k + 1] - rod.points[k]);
    if (arc <= len) break;
    arc -= len;
  }
  const double len = norm(rod.points[k + 1] - rod.points[k]);
  return {rod.point_at(k, std::clamp(arc / len, 0.0, 1.0)), rod.normal(k)};
}

}  // namespace

double GhostFluid::tip_window() const {
  if (!(options_.tip_cells > 0)) return 0.0;
  const Rod& rod = band_.rod();
  double total = 0;
  for (std::size_t k = 0; k < rod.segments(); ++k)
    total += norm(rod.points[k + 1] - rod.points[k]);
  const double h = std::max(band_.grid().dx, band_.grid().dy);
  const double n = std::max(1.0, total / (kTipReferenceCells * h));  // rod cells / 50, at least 1
  const double cells = options_.tip_cells * std::pow(n, options_.tip_growth_power) +
                       options_.tip_growth_cells * std::log2(n);
  return std::min(cells * h, 0.25 * total);
}

FacePressures GhostFluid::load_pressures(Vec2 xq, Vec2 n) const {
  if (!(options_.tip_cells > 0)) return face_pressures(xq, n);
  const Rod& rod = band_.rod();
  // arc length of the closest point of the centerline
  double best = INFINITY, arc = 0, total = 0;
  for (std::size_t k = 0; k < rod.segments(); ++k) {
    const Vec2 p0 = rod.points[k], p1 = rod.points[k + 1];
    const double len = norm(p1 - p0), s = closest_parameter(xq, p0, p1);
    const double d = norm(xq - (p0 + s * (p1 - p0)));
    if (d < best) best = d, arc = total + s * len;
    total += len;
  }
  const double a = tip_window();
  if (!(a > 0) || (arc >= a && arc <= total - a)) return face_pressures(xq, n);
  // distance from the nearer tip, and the arc length of the point at distance r from it
  const bool first = arc < a;
  const double dq = first ? arc : total - arc;
  auto arc_of = [&](double r) { return first ? r : total - r; };
  // least-squares line p = c0 + c1 (r - rm) through the fit points, for each face of the query
  std::array<double, kFitPoints> r, pp, pm;
  double rm = 0;
  for (int k = 0; k < kFitPoints; ++k) {
    r[std::size_t(k)] = a * (1.0 + double(k) / (kFitPoints - 1));
    rm += r[std::size_t(k)] / kFitPoints;
    const ArcPoint at = point_at_arc(rod, arc_of(r[std::size_t(k)]));
    FacePressures fp = face_pressures(at.x, at.n);
    if (dot(n, at.n) < 0) std::swap(fp.p_plus, fp.p_minus);  // the query's + face is the other one
    pp[std::size_t(k)] = fp.p_plus, pm[std::size_t(k)] = fp.p_minus;
  }
  auto line_at = [&](const std::array<double, kFitPoints>& p) {
    double mean = 0, sxy = 0, sxx = 0;
    for (int k = 0; k < kFitPoints; ++k)
      mean += p[std::size_t(k)] / kFitPoints;
    for (int k = 0; k < kFitPoints; ++k) {
      const double dr = r[std::size_t(k)] - rm;
      sxy += dr * (p[std::size_t(k)] - mean), sxx += dr * dr;
    }
    return mean + (sxy / sxx) * (dq - rm);
  };
  return {line_at(pp), line_at(pm)};
}

}  // namespace thinfsi::ghost
