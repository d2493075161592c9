#include "figures.hpp"

#include <cmath>

#include "fluid/exact_plate.hpp"

namespace thinfsi::coordinator {

PlateFigures plate_figures(const coupling::InterfaceState& plate, const coupling::Pressures& p,
                           double rho_inf, double u_inf, double p_inf, double gamma) {
  PlateFigures f;
  const coupling::Quadrature& q = plate.quadrature;
  const std::vector<double>& nodes = plate.geometry.points;
  const std::size_t n = q.points.size() / 2, m = nodes.size() / 2;
  if (n < 1 || m < 2) return f;
  // The chord from the first node (leading edge) to the last (trailing edge).
  const double x0 = nodes[0], y0 = nodes[1];
  const double x1 = nodes[2 * m - 2], y1 = nodes[2 * m - 1];
  const double chord_x = std::abs(x1 - x0);  // c: projection on the flow direction
  f.alpha_deg = std::atan2(y0 - y1, x1 - x0) * 180.0 / M_PI;
  f.mach = u_inf / std::sqrt(gamma * p_inf / rho_inf);
  const Load load = integrate_load(q, p);
  f.lift = load.fy / (gamma * p_inf * chord_x);
  double sw = 0, sl = 0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = (q.points[2 * k] - std::min(x0, x1)) / chord_x;
    if (s < 0.25 || s > 0.75) continue;
    sw += p.p_minus[k], sl += p.p_plus[k], ++count;
  }
  f.p_windward = count ? sw / count / p_inf : NAN;
  f.p_leeward = count ? sl / count / p_inf : NAN;
  const thinfsi::fluid::PlateExact exact =
      thinfsi::fluid::plate_exact(f.mach, f.alpha_deg * M_PI / 180.0, gamma, x0, y0, x1, y1);
  f.p_windward_exact = exact.p_windward, f.p_leeward_exact = exact.p_leeward;
  f.lift_exact = exact.lift();
  f.lift_error_percent = 100.0 * (f.lift - f.lift_exact) / f.lift_exact;
  return f;
}

thinfsi::common::Json plate_figures_json(const PlateFigures& f) {
  thinfsi::common::Json j;
  j["alpha_deg"] = f.alpha_deg;
  j["mach"] = f.mach;
  j["lift"] = f.lift;
  j["lift_exact"] = f.lift_exact;
  j["lift_error_percent"] = f.lift_error_percent;
  j["p_windward_over_p_inf"] = f.p_windward;
  j["p_windward_exact"] = f.p_windward_exact;
  j["p_leeward_over_p_inf"] = f.p_leeward;
  j["p_leeward_exact"] = f.p_leeward_exact;
  return j;
}

}  // namespace thinfsi::coordinator
