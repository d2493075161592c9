// Large deflection: a cantilever under a tip dead load P perpendicular to the undeformed rod,
// against the exact (inextensible) elastica, computed here by shooting.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

struct TipExact {
  double x, y, theta;
};

// Elastica of a cantilever of unit length clamped along x at s = 0, tip load P along +y:
// EI theta'' = -P cos(theta), theta(0) = 0, theta'(1) = 0 (free end), x' = cos theta, y' = sin
// theta. With alpha = P L^2 / EI, shoot on kappa0 = theta'(0) in (0, alpha] by bisection (theta'(1)
// grows with kappa0 on the first branch), RK4 with 20000 steps: the tip is exact to ~1e-12.
TipExact exact_elastica(double alpha) {
  auto integrate = [alpha](double kappa0) {
    std::array<double, 4> y{0, kappa0, 0, 0};  // theta, theta', x, y
    auto rhs = [alpha](const std::array<double, 4>& s) {
      return std::array<double, 4>{s[1], -alpha * std::cos(s[0]), std::cos(s[0]), std::sin(s[0])};
    };
    const int n = 20000;
    const double h = 1.0 / n;
    for (int i = 0; i < n; ++i) {
      auto k1 = rhs(y);
      std::array<double, 4> t;
      for (int j = 0; j < 4; ++j)
        t[j] = y[j] + 0.5 * h * k1[j];
      auto k2 = rhs(t);
      for (int j = 0; j < 4; ++j)
        t[j] = y[j] + 0.5 * h * k2[j];
      auto k3 = rhs(t);
      for (int j = 0; j < 4; ++j)
        t[j] = y[j] + h * k3[j];
      auto k4 = rhs(t);
      for (int j = 0; j < 4; ++j)
        y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return y;
  };
  double lo = 0, hi = alpha;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (integrate(mid)[1] < 0 ? lo : hi) = mid;
  }
  const auto y = integrate(0.5 * (lo + hi));
  return {y[2], y[3], y[0]};
}

// 20 elements, the paper's section (E A L^2 / E I = 4.4e5, so the axial strain P/EA ~ 1e-5 is
// negligible against the 0.5 % tolerance). Loads rotate the tip by 55 and 75 degrees.
TEST(RodElastica, CantileverTipLoadMatchesExactElastica) {
  for (double alpha : {3.0, 10.0}) {
    const TipExact ex = exact_elastica(alpha);
    thinfsi::rod::RodParams p = rodtest::paper_params(20);
    p.supports = {{0, true, true, true}};
    p.newmark.max_iter = 100;
    thinfsi::rod::Rod rod(p);
    const double EI = 6e9 * 2.25e-9;
    std::vector<double> f(rod.num_dofs(), 0.0);
    f[3 * 20 + 1] = alpha * EI;
    rod.set_nodal_forces(f);
    const thinfsi::rod::StepReport& r = rod.solve_static(40);
    const double x = rod.positions()[60], y = rod.positions()[61], th = rod.positions()[62];
    const double ey = std::abs(y - ex.y) / ex.y;
    const double ex_ = std::abs((1 - x) - (1 - ex.x)) / (1 - ex.x);
    const double et = std::abs(th - ex.theta) / ex.theta;
    std::printf(
        "  PL^2/EI = %4.1f: exact tip (x, y, theta) = (%.6f, %.6f, %.2f deg); 20 elements: "
        "(%.6f, %.6f, %.2f deg)\n    relative error: deflection %.2e, shortening %.2e, rotation "
        "%.2e (%d Newton iterations in 40 increments)\n",
        alpha, ex.x, ex.y, ex.theta * 180 / std::numbers::pi, x, y, th * 180 / std::numbers::pi, ey,
        ex_, et, r.iterations);
    EXPECT_GT(ex.theta, std::numbers::pi / 4);
    EXPECT_LT(ey, 5e-3);
    EXPECT_LT(ex_, 5e-3);
    EXPECT_LT(et, 5e-3);
  }
}

}  // namespace
