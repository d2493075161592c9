// The isentropic vortex (Yee, Sandham & Djomehri 1999; Shu 1998): a smooth exact solution of
// the 2D Euler equations that the scheme must converge to at second order. Free stream
// rho = p = 1, (u, v) = (1, 1), on the periodic square [-5, 5]^2, with the perturbation of
// strength beta = 5 (r^2 = x^2 + y^2, T = p / rho):
//   (du, dv) = beta / (2 pi) exp((1 - r^2) / 2) (-y, x),
//   dT = -(gamma - 1) beta^2 / (8 gamma pi^2) exp(1 - r^2),   rho = T^(1/(gamma-1)), p = rho T,
// advected diagonally for one period (t = 10), after which the exact solution is the initial one.
// For every flux at N = 32, 64, 128 cells a side: the L1 error of density, and the observed order
// log2(e_N / e_2N) >= 1.8 at the finest pair.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

const Gas kAir{1.4};
constexpr double kBeta = 5.0, kHalf = 5.0, kPeriod = 10.0;

Primitive vortex(double x, double y) {
  const double g = kAir.gamma, pi = std::numbers::pi;
  const double r2 = x * x + y * y;
  const double du = kBeta / (2.0 * pi) * std::exp(0.5 * (1.0 - r2));
  const double T = 1.0 - (g - 1.0) * kBeta * kBeta / (8.0 * g * pi * pi) * std::exp(1.0 - r2);
  const double rho = std::pow(T, 1.0 / (g - 1.0));
  return {rho, 1.0 - du * y, 1.0 + du * x, rho * T};
}

// Exact solution at time t: the initial field moved by (t, t), periodic in both directions.
double exact_density(double x, double y, double t) {
  const auto wrap = [](double z) {
    return z - 2.0 * kHalf * std::floor((z + kHalf) / (2.0 * kHalf));
  };
  return vortex(wrap(x - t), wrap(y - t)).rho;
}

double vortex_l1_error(FluxKind flux, int n, double t_end) {
  const double h = 2.0 * kHalf / n;
  const SideBc periodic{BcKind::kPeriodic, {}};
  Solver s(Grid{n, n, -kHalf, -kHalf, h, h}, kAir, {periodic, periodic, periodic, periodic},
           {flux, 0.5, CflForm::kSum, 1});
  s.set_initial(vortex);
  while (s.time() < t_end) {
    s.step(std::min(s.stable_dt(), t_end - s.time()));
    if (t_end - s.time() < 1e-12 * t_end) break;
  }
  double l1 = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      l1 +=
          std::abs(s.primitive(i, j).rho - exact_density(s.grid().xc(i), s.grid().yc(j), s.time()));
  return l1 * h * h;
}

class Vortex : public ::testing::TestWithParam<FluxKind> {};

TEST_P(Vortex, ConvergesAtSecondOrder) {
  const int sizes[] = {32, 64, 128};
  double e[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = vortex_l1_error(GetParam(), sizes[k], kPeriod);
    std::printf("[ vortex ] %-7s N=%3d  L1(rho) = %.4e%s",
                std::string(flux_name(GetParam())).c_str(), sizes[k], e[k], k ? "" : "\n");
    if (k) std::printf("  order %.3f\n", std::log2(e[k - 1] / e[k]));
  }
  EXPECT_GE(std::log2(e[1] / e[2]), 1.8);
}

INSTANTIATE_TEST_SUITE_P(EveryFlux, Vortex, ::testing::ValuesIn(kAllFluxKinds),
                         [](const ::testing::TestParamInfo<FluxKind>& p) {
                           return std::string(flux_name(p.param));
                         });

}  // namespace
}  // namespace thinfsi::fluid