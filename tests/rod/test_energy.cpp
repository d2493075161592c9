// Energy of a free vibration: conserved by the trapezoidal rule (beta = 1/4,
// gamma = 1/2), dissipated by the paper's beta = 1/2, gamma = 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

struct EnergyHistory {
  double e0 = 0, max_dev = 0, final = 0, max_tip = 0;
  int max_iter = 0;
};

// A 20-element cantilever with the paper's section, straight, given at t = 0 the velocity of its
// first Euler-Bernoulli mode (y and theta), scaled so that the tip would move by `amp` L in linear
// theory (0.5 L reaches 0.47 L and 40 degrees of tip rotation: geometrically nonlinear). The first
// period is T1 = 2 pi / omega1, omega1 = 1.8751^2 sqrt(EI / rho A) = 12.92 rad/s; dt = T1 /
// per_period.
EnergyHistory swing(double beta, double gamma, double amp, int per_period, int steps) {
  const int ne = 20;
  thinfsi::rod::RodParams p = rodtest::paper_params(ne);
  p.supports = {{0, true, true, true}};
  p.newmark = {beta, gamma, 1e-10, 50};
  thinfsi::rod::Rod rod(p);
  const double bl = 1.8751040687119611, w1 = bl * bl * std::sqrt(6e9 * 2.25e-9 / 1.0);
  const double sg = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  auto phi = [&](double s) {
    return std::cosh(bl * s) - std::cos(bl * s) - sg * (std::sinh(bl * s) - std::sin(bl * s));
  };
  auto dphi = [&](double s) {
    return bl *
           (std::sinh(bl * s) + std::sin(bl * s) - sg * (std::cosh(bl * s) - std::cos(bl * s)));
  };
  std::vector<double> x(rod.positions().begin(), rod.positions().end()), v(x.size(), 0.0);
  for (int a = 1; a <= ne; ++a) {
    const double s = double(a) / ne;
    v[3 * a + 1] = amp * w1 * phi(s) / phi(1.0);
    v[3 * a + 2] = amp * w1 * dphi(s) / phi(1.0);
  }
  rod.set_state(x, v);
  rod.initialize_acceleration();
  auto energy = [&rod] {
    return rod.kinetic_energy() + rod.membrane_energy() + rod.bending_energy();
  };
  EnergyHistory h;
  h.e0 = energy();
  const double dt = 2 * std::numbers::pi / w1 / per_period;
  for (int n = 0; n < steps; ++n) {
    h.max_iter = std::max(h.max_iter, rod.advance(dt).iterations);
    h.max_dev = std::max(h.max_dev, std::abs(energy() - h.e0) / h.e0);
    h.max_tip = std::max(h.max_tip, std::abs(rod.positions()[3 * ne + 1]));
  }
  h.final = energy() / h.e0;
  return h;
}

// Trapezoidal rule: for a linear system the discrete energy is exactly conserved; for this
// nonlinear one it oscillates with an O(dt^2) amplitude without drifting. 4000 steps of T1/400
// (10 periods): tolerance 5e-4 of E0 (measured 6.7e-5; the dissipative case below loses 99.9%).
// The O(dt^2) claim is checked too: halving dt must divide the deviation by 4 (accepted 2.5 .. 6).
// Limitation (docs/rod.md): the trapezoidal rule is not unconditionally stable for nonlinear
// elastodynamics; at dt = T1/100 the unresolved axial modes of this slender rod (E A L^2 / E I =
// 4.4e5) gain energy until Newton fails, which is why the paper uses beta = 1/2, gamma = 1.
TEST(RodEnergy, TrapezoidalRuleConservesEnergyOfLargeFreeVibration) {
  const EnergyHistory h = swing(0.25, 0.5, 0.5, 400, 4000);
  std::printf(
      "  beta = 1/4, gamma = 1/2, dt = T1/400, 4000 steps: E0 = %.4f J, max tip deflection %.3f "
      "m, max |E - E0|/E0 = %.2e, E_end/E0 - 1 = %.1e, <= %d Newton iterations per step\n",
      h.e0, h.max_tip, h.max_dev, h.final - 1, h.max_iter);
  EXPECT_GT(h.max_tip, 0.45);
  EXPECT_LT(h.max_dev, 5e-4);

  const EnergyHistory a = swing(0.25, 0.5, 0.3, 200, 4000), b = swing(0.25, 0.5, 0.3, 400, 8000);
  std::printf(
      "  amplitude 0.3 L over 20 periods: max |E - E0|/E0 = %.2e (T1/200), %.2e (T1/400), "
      "ratio %.2f\n",
      a.max_dev, b.max_dev, a.max_dev / b.max_dev);
  EXPECT_GT(a.max_dev / b.max_dev, 2.5);
  EXPECT_LT(a.max_dev / b.max_dev, 6.0);
}

// beta = 1/2, gamma = 1: first-order accurate, numerically dissipative (the paper's choice to reach
// a steady inflated shape). Same swing at dt = T1/100: after 4000 steps (40 periods) less than 10%
// of the energy may remain.
TEST(RodEnergy, PaperNewmarkParametersDissipateEnergy) {
  const EnergyHistory h = swing(0.5, 1.0, 0.5, 100, 4000);
  std::printf(
      "  beta = 1/2, gamma = 1, dt = T1/100, 4000 steps: E_end/E0 = %.3e, <= %d Newton "
      "iterations\n",
      h.final, h.max_iter);
  EXPECT_LT(h.final, 0.1);
}

// The spectral radius of Newmark's amplification matrix for x'' + omega^2 x = 0 at
// Omega = omega dt (consistent initial acceleration): per step a mode keeps rho of its amplitude.
double newmark_rho(double beta, double gamma, double Omega) {
  const double O2 = Omega * Omega, d = 1.0 + beta * O2;
  // State (x, dt v): x1 = a x0 + b u0, u1 = c x0 + e u0.
  const double a = (1.0 - (0.5 - beta) * O2) / d, b = 1.0 / d;
  const double c = -O2 * ((1.0 - gamma) + gamma * a), e = 1.0 - O2 * gamma * b;
  const double tr = a + e, det = a * e - b * c, disc = tr * tr / 4.0 - det;
  if (disc < 0.0) return std::sqrt(det);  // complex pair: |lambda|^2 = det
  return std::max(std::abs(tr / 2.0 + std::sqrt(disc)), std::abs(tr / 2.0 - std::sqrt(disc)));
}

// How much the paper's beta = 1/2, gamma = 1 damps a mode, measured on the rod against the exact
// discrete decay: a small (linear) first-mode swing for 10 periods at 860, 100 and 25 steps a
// period keeps rho^(2N) of its energy, rho the scheme's spectral radius at Omega = 2 pi / steps.
// 860 steps a period is the flexible case's breathing (6 ms at 7 us): 1.1 % of the amplitude a
// cycle (docs/validation.md, "Settled shape"), so the scheme cannot bring that mode to rest in
// 24 ms; 25 steps a period loses 32 % a cycle. Tolerance: 1 % of the logarithm, measured 0.01 to
// 0.7 % (the energy of a damped swing wobbles within a cycle, and a little of it starts in faster
// modes).
TEST(RodEnergy, PaperNewmarkDampsAModeAsItsAmplificationMatrixSays) {
  for (const int per_period : {860, 100, 25}) {
    const int steps = 10 * per_period;
    const EnergyHistory h = swing(0.5, 1.0, 1e-3, per_period, steps);
    const double rho = newmark_rho(0.5, 1.0, 2.0 * std::numbers::pi / per_period);
    const double expected = std::pow(rho, 2.0 * steps);
    std::printf(
        "  %4d steps a period, 10 periods: E_end/E0 = %.4e, exact discrete %.4e (amplitude kept "
        "per cycle %.4f)\n",
        per_period, h.final, expected, std::pow(rho, per_period));
    EXPECT_NEAR(std::log(h.final) / std::log(expected), 1.0, 0.01) << per_period;
  }
  // The trapezoidal rule keeps every mode: rho = 1.
  EXPECT_NEAR(newmark_rho(0.25, 0.5, 0.3), 1.0, 1e-14);
}

}  // namespace
