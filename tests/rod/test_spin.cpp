// A free rod spinning rigidly through several turns: the chord rotation stays continuous past 180
// and 360 degrees, the strain is the physical centrifugal one, and the energy error is O(dt^2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

struct Spin {
  double theta_error, chord_error, max_strain, max_dev;
};

// 10 elements (paper's section), no supports, spinning at omega = 10 rad/s about the middle
// (v = omega x r, theta' = omega) to omega t = 20 rad (3.2 turns), trapezoidal rule.
Spin spin(double dt) {
  thinfsi::rod::RodParams p = rodtest::paper_params(10, {-0.5, 0}, {0.5, 0});
  p.newmark = {0.25, 0.5, 1e-10, 25};
  thinfsi::rod::Rod rod(p);
  const double omega = 10;
  std::vector<double> x(rod.positions().begin(), rod.positions().end()), v(x.size(), 0.0);
  for (int a = 0; a < rod.num_nodes(); ++a) {
    v[3 * a] = -omega * x[3 * a + 1];
    v[3 * a + 1] = omega * x[3 * a];
    v[3 * a + 2] = omega;
  }
  rod.set_state(x, v);
  rod.initialize_acceleration();
  const double e0 = rod.kinetic_energy();
  Spin s{0, 0, 0, 0};
  const int steps = int(std::lround(2.0 / dt));
  for (int n = 0; n < steps; ++n) {
    rod.advance(dt);
    const double e = rod.kinetic_energy() + rod.membrane_energy() + rod.bending_energy();
    s.max_dev = std::max(s.max_dev, std::abs(e - e0) / e0);
    const auto q = rod.positions();
    for (int a = 0; a < rod.num_elements(); ++a) {
      const double l = std::hypot(q[3 * a + 3] - q[3 * a], q[3 * a + 4] - q[3 * a + 1]);
      s.max_strain = std::max(s.max_strain, std::abs(l / 0.1 - 1));
    }
  }
  const auto q = rod.positions();
  const double expected = omega * rod.time();
  s.theta_error = q[3 * 5 + 2] - expected;
  const double chord = std::atan2(q[3 * 10 + 1] - q[1], q[3 * 10] - q[0]);
  s.chord_error = std::remainder(chord - expected, 2 * std::numbers::pi);
  return s;
}

// Strain: the centrifugal tension N = rho A omega^2 (L^2/4 - X^2) / 2 has peak strain
// rho omega^2 L^2 / (8 E) = 2.08e-6; started stress-free, the rod overshoots to about twice that,
// so the bound is 2.5 x 2.08e-6 at both time steps. Energy: the trapezoidal rule is exact for
// neither rotation nor this coupling; its error must be O(dt^2): halving dt divides it by 3 .. 5,
// and it stays below 2 (omega dt)^2 at dt = 1 ms. Angles: the section rotation and the end-to-end
// chord angle within 2e-3 rad of omega t after 20 rad (a wrong branch would be off by >= pi).
TEST(RodSpin, FreeRodSpinsThroughSeveralTurns) {
  const Spin a = spin(1e-3), b = spin(5e-4);
  const double centrifugal = 1000.0 * 100 * 1 / (8 * 6e9);
  for (const Spin& s : {a, b}) {
    std::printf(
        "  omega t = 20 rad: theta - omega t = %.1e rad, chord angle error %.1e rad, max "
        "strain %.2e (centrifugal %.2e), max |E - E0|/E0 = %.2e\n",
        s.theta_error, s.chord_error, s.max_strain, centrifugal, s.max_dev);
    EXPECT_LT(std::abs(s.theta_error), 2e-3);
    EXPECT_LT(std::abs(s.chord_error), 2e-3);
    EXPECT_LT(s.max_strain, 2.5 * centrifugal);
  }
  EXPECT_LT(a.max_dev, 2e-4);
  EXPECT_GT(a.max_dev / b.max_dev, 3.0);
  EXPECT_LT(a.max_dev / b.max_dev, 5.0);
}

}  // namespace
