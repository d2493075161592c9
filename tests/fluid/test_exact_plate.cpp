// Exact oblique-shock and Prandtl-Meyer values against the table of docs/method.md 4.1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fluid/exact_plate.hpp"

namespace {
double rad(double d) {
  return d * std::numbers::pi / 180.0;
}
}  // namespace

TEST(ExactPlate, PlateauPressuresMatchTheTable) {
  const double alpha[] = {5, 10, 15, 18};
  const double wind[] = {1.2946, 1.6611, 2.1380, 2.5515};
  const double lee[] = {0.7619, 0.5708, 0.4196, 0.3453};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(thinfsi::fluid::oblique_shock(1.8, rad(alpha[k]), 1.4).p_ratio, wind[k], 6e-5)
        << alpha[k];
    EXPECT_NEAR(thinfsi::fluid::prandtl_meyer_expansion(1.8, rad(alpha[k]), 1.4).p_ratio, lee[k],
                6e-5)
        << alpha[k];
  }
  const thinfsi::fluid::PlateExact e =
      thinfsi::fluid::plate_exact(1.8, rad(18), 1.4, 0.35, 0.66, 1.35, 0.34);
  EXPECT_NEAR(e.lift(), 1.5759, 1e-4);
}

TEST(ExactPlate, DetachmentNearNineteenDegrees) {
  EXPECT_NEAR(thinfsi::fluid::max_deflection(1.8, 1.4) * 180 / std::numbers::pi, 19.2, 0.05);
  EXPECT_THROW(thinfsi::fluid::oblique_shock(1.8, rad(19.5), 1.4), std::domain_error);
}

TEST(ExactPlate, ThetaBetaMachIsSatisfied) {
  const thinfsi::fluid::ObliqueShock s = thinfsi::fluid::oblique_shock(2.0, rad(10), 1.4);
  EXPECT_NEAR(s.beta * 180 / std::numbers::pi, 39.31, 0.01);  // standard tables
  const double m = 2.0, b = s.beta;
  const double th = std::atan(2 / std::tan(b) * (m * m * std::sin(b) * std::sin(b) - 1) /
                              (m * m * (1.4 + std::cos(2 * b)) + 2));
  EXPECT_NEAR(th, rad(10), 1e-12);
}

TEST(ExactPlate, PrandtlMeyerInverts) {
  EXPECT_NEAR(thinfsi::fluid::prandtl_meyer(2.0, 1.4) * 180 / std::numbers::pi, 26.38, 0.01);
  EXPECT_NEAR(thinfsi::fluid::inverse_prandtl_meyer(thinfsi::fluid::prandtl_meyer(2.7, 1.4), 1.4),
              2.7, 1e-10);
}

TEST(ExactPlate, TrailingEdgeWavesBalancePressure) {
  const thinfsi::fluid::PlateExact e =
      thinfsi::fluid::plate_exact(1.8, rad(10), 1.4, 0.35, 0.59, 1.35, 0.41);
  const double above =
      e.p_leeward * thinfsi::fluid::oblique_shock(e.mach_leeward, e.te_turn, 1.4).p_ratio;
  const double below =
      e.p_windward *
      thinfsi::fluid::prandtl_meyer_expansion(e.mach_windward, e.te_turn, 1.4).p_ratio;
  EXPECT_NEAR(above, below, 1e-9);
  EXPECT_NEAR(e.pressure(0.85, 0.45), e.p_windward, 1e-12);  // below the plate, behind the shock
  EXPECT_NEAR(e.pressure(1.2, 0.5), e.p_leeward, 1e-12);     // above it, behind the fan
  EXPECT_NEAR(e.pressure(0.2, 0.5), 1.0, 1e-12);             // upstream
}

TEST(ExactPlate, PistonShockSpeed) {
  // weak piston: the acoustic limit; strong piston: S -> (gamma + 1) / 2 up
  EXPECT_NEAR(thinfsi::fluid::piston_shock_speed(1e-8, 1.0, 1.4), 1.0, 1e-7);
  EXPECT_NEAR(thinfsi::fluid::piston_shock_speed(1e4, 1.0, 1.4) / 1e4, 1.2, 1e-6);
}
