// Centerline points, quadrature and the pressure load of eq. (21) (see loads.hpp).
#include "rod/loads.hpp"

#include "rod/error.hpp"

#include <cmath>
#include <string>

namespace thinfsi::rod {

GaussRule gauss_rule(int points) {
  GaussRule r;
  r.n = points;
  // Points and weights on [-1, 1], mapped to [0, 1].
  auto set = [&r](int i, double s, double w) {
    r.xi[i] = 0.5 * (1 + s);
    r.w[i] = 0.5 * w;
  };
  switch (points) {
    case 1:
      set(0, 0.0, 2.0);
      break;
    case 2: {
      const double s = 1 / std::sqrt(3.0);
      set(0, -s, 1.0), set(1, s, 1.0);
      break;
    }
    case 3: {
      const double s = std::sqrt(0.6);
      set(0, -s, 5.0 / 9), set(1, 0.0, 8.0 / 9), set(2, s, 5.0 / 9);
      break;
    }
    case 4: {
      const double a = std::sqrt(3.0 / 7 - 2.0 / 7 * std::sqrt(1.2));
      const double b = std::sqrt(3.0 / 7 + 2.0 / 7 * std::sqrt(1.2));
      const double wa = (18 + std::sqrt(30.0)) / 36, wb = (18 - std::sqrt(30.0)) / 36;
      set(0, -b, wb), set(1, -a, wa), set(2, a, wa), set(3, b, wb);
      break;
    }
    default:
      throw Error("rod: quadrature_points_per_element = " + std::to_string(points) +
                  " is not supported; use 1, 2, 3 or 4");
  }
  return r;
}

CurvePoint centerline_point(const ElementKinematics& k, const Vec6& q, double xi) {
  const double om = 1 - xi;
  const double H2 = xi * om * om, H4 = xi * xi * (xi - 1);
  const double dH2 = om * (1 - 3 * xi), dH4 = xi * (3 * xi - 2);
  const double w = k.l * (H2 * k.t1 + H4 * k.t2);     // transverse offset
  const double dw = k.l * (dH2 * k.t1 + dH4 * k.t2);  // its xi-derivative
  const double nx = -k.ey, ny = k.ex;
  CurvePoint p;
  p.x = {q[0] + xi * k.l * k.ex + w * nx, q[1] + xi * k.l * k.ey + w * ny};
  p.dx_dxi = {k.l * k.ex + dw * nx, k.l * k.ey + dw * ny};
  return p;
}

void add_pressure_forces(const ElementKinematics& k, const GaussRule& rule,
                         std::span<const double> dp, Vec6& f) {
  const double nx = -k.ey, ny = k.ex;
  double a1 = 0, a2 = 0, b1 = 0, b2 = 0, m1 = 0, m2 = 0;
  for (int g = 0; g < rule.n; ++g) {
    const double xi = rule.xi[g], om = 1 - xi;
    const double dw_l = om * (1 - 3 * xi) * k.t1 + xi * (3 * xi - 2) * k.t2;  // w' = dw/dx1
    // dp rot90(dx/dxi) = dp l (n - w' e): transverse dp l, axial -dp l w'.
    const double trans = dp[g] * k.l * rule.w[g];
    const double axial = -trans * dw_l;
    a1 += om * axial, a2 += xi * axial;
    b1 += (1 - 3 * xi * xi + 2 * xi * xi * xi) * trans;  // H1
    b2 += (3 * xi * xi - 2 * xi * xi * xi) * trans;      // H3
    m1 += k.l * xi * om * om * trans;                    // l H2
    m2 += k.l * xi * xi * (xi - 1) * trans;              // l H4
  }
  f[0] += a1 * k.ex + b1 * nx;
  f[1] += a1 * k.ey + b1 * ny;
  f[2] += m1;
  f[3] += a2 * k.ex + b2 * nx;
  f[4] += a2 * k.ey + b2 * ny;
  f[5] += m2;
}

}  // namespace thinfsi::rod