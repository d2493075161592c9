// The exact Riemann solver (exact_riemann.hpp) against Toro's tabulated star values and against
// the jump conditions its sampled solution must satisfy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "fluid/exact_riemann.hpp"

namespace thinfsi::fluid {
namespace {

const Gas kAir{1.4};

struct ToroTest {
  const char* name;
  Primitive left, right;
  // Toro, Riemann Solvers, 3rd ed., Table 4.2 (p*, u*) and Table 4.3 (rho*L, rho*R)
  double p_star, u_star, rho_star_left, rho_star_right;
  double p_digits_unit, u_digits_unit, rho_l_unit, rho_r_unit;  // unit of the last printed digit
};

const ToroTest kToro[] = {
    {"test1",
     {1.0, 0.0, 0.0, 1.0},
     {0.125, 0.0, 0.0, 0.1},
     0.30313,
     0.92745,
     0.42632,
     0.26557,
     1e-5,
     1e-5,
     1e-5,
     1e-5},
    {"test2",
     {1.0, -2.0, 0.0, 0.4},
     {1.0, 2.0, 0.0, 0.4},
     0.00189,
     0.00000,
     0.02185,
     0.02185,
     1e-5,
     1e-5,
     1e-5,
     1e-5},
    {"test3",
     {1.0, 0.0, 0.0, 1000.0},
     {1.0, 0.0, 0.0, 0.01},
     460.894,
     19.5975,
     0.57506,
     5.99924,
     1e-3,
     1e-4,
     1e-5,
     1e-5},
    {"test4",
     {1.0, 0.0, 0.0, 0.01},
     {1.0, 0.0, 0.0, 100.0},
     46.0950,
     -6.19633,
     5.99242,
     0.57511,
     1e-4,
     1e-5,
     1e-5,
     1e-5},
    {"test5",
     {5.99924, 19.5975, 0.0, 460.894},
     {5.99242, -6.19633, 0.0, 46.0950},
     1691.64,
     8.68975,
     14.2823,
     31.0426,
     1e-2,
     1e-5,
     1e-4,
     1e-4},
};

TEST(ExactRiemann, ToroStarValuesToTheTabulatedDigits) {
  for (const ToroTest& t : kToro) {
    if (std::string(t.name) == "test5") continue;  // see the next test
    SCOPED_TRACE(t.name);
    const ExactRiemann rs(t.left, t.right, kAir);
    // Toro prints rounded values: ours must round to them, |ours - table| <= half a unit.
    EXPECT_NEAR(rs.p_star(), t.p_star, 0.5 * t.p_digits_unit);
    EXPECT_NEAR(rs.u_star(), t.u_star, 0.5 * t.u_digits_unit);
    EXPECT_NEAR(rs.rho_star_left(), t.rho_star_left, 0.5 * t.rho_l_unit);
    EXPECT_NEAR(rs.rho_star_right(), t.rho_star_right, 0.5 * t.rho_r_unit);
    EXPECT_LE(rs.iterations(), 8);
    std::printf("[ toro ] %s: p* = %.6g (table %.6g), u* = %.6g (table %.6g), %d iterations\n",
                t.name, rs.p_star(), t.p_star, rs.u_star(), t.u_star, rs.iterations());
  }
}

// Toro's test 5 is the collision of the shocks of tests 3 and 4: its data are the star states
// next to those shocks, which Table 4.1 prints to six digits. Toro's p* = 1691.64, u* = 8.68975
// are reproduced from the unrounded states; from the printed (rounded) data the solution moves by
// a few parts in a million (p* = 1691.647, u* = 8.689774), more than the printed digits.
TEST(ExactRiemann, ToroTest5FromTheUnroundedStatesOfTests3And4) {
  const ExactRiemann t3(kToro[2].left, kToro[2].right, kAir),
      t4(kToro[3].left, kToro[3].right, kAir);
  const Primitive L{t3.rho_star_right(), t3.u_star(), 0.0, t3.p_star()};
  const Primitive R{t4.rho_star_left(), t4.u_star(), 0.0, t4.p_star()};
  const ExactRiemann rs(L, R, kAir);
  EXPECT_NEAR(rs.p_star(), 1691.64, 0.005);
  EXPECT_NEAR(rs.u_star(), 8.68975, 0.000005);
  EXPECT_NEAR(rs.rho_star_left(), 14.2823, 0.00005);
  EXPECT_NEAR(rs.rho_star_right(), 31.0426, 0.00005);
  // the rounded data: within 1e-5 relative of the table
  const ExactRiemann rounded(kToro[4].left, kToro[4].right, kAir);
  EXPECT_NEAR(rounded.p_star(), 1691.64, 1e-5 * 1691.64);
  EXPECT_NEAR(rounded.u_star(), 8.68975, 1e-5 * 8.68975);
}

TEST(ExactRiemann, StarStateSolvesThePressureFunction) {
  for (const ToroTest& t : kToro) {
    SCOPED_TRACE(t.name);
    const RiemannSolution s = solve_riemann(t.left, t.right, kAir);
    const double cL = kAir.sound_speed(t.left.rho, t.left.p);
    const double cR = kAir.sound_speed(t.right.rho, t.right.p);
    const auto fL = riemann_detail::pressure_function(s.p_star, t.left, cL, kAir);
    const auto fR = riemann_detail::pressure_function(s.p_star, t.right, cR, kAir);
    const double scale = cL + cR + std::abs(t.right.u - t.left.u);
    EXPECT_NEAR(fL.f + fR.f + t.right.u - t.left.u, 0.0, 1e-13 * scale);    // eq. 4.5
    EXPECT_NEAR(t.right.u + fR.f - (t.left.u - fL.f), 0.0, 1e-13 * scale);  // both sides agree
  }
}

TEST(ExactRiemann, SampledSolutionIsContinuousInFansAndObeysJumpConditions) {
  for (const ToroTest& t : kToro) {
    SCOPED_TRACE(t.name);
    const ExactRiemann rs(t.left, t.right, kAir);
    // scan x/t: wherever W jumps the Rankine-Hugoniot conditions must hold with some speed S;
    // wherever it does not, the change must be small (fans are continuous).
    const double smax = rs.solution().max_abs_speed(kAir) * 1.1;
    const int n = 200000;
    Primitive prev = rs.sample(-smax);
    EXPECT_EQ(prev.rho, t.left.rho);
    for (int k = 1; k <= n; ++k) {
      const double s = -smax + 2.0 * smax * k / n;
      const Primitive w = rs.sample(s);
      const double jump = std::abs(w.rho - prev.rho) / std::max(w.rho, prev.rho);
      if (jump > 1e-3) {
        // mass and momentum fluxes in the frame of the discontinuity, S = s
        const double m1 = prev.rho * (prev.u - s), m2 = w.rho * (w.u - s);
        const double mscale = std::max(std::abs(m1), w.rho * std::abs(w.u) + 1e-12);
        EXPECT_NEAR(m1, m2, 1e-3 * mscale + 1e-3 * std::abs(w.rho - prev.rho) * smax) << s;
        if (std::abs(m1) < 1e-6 * mscale) {  // contact: p and u continuous
          EXPECT_NEAR(w.p, prev.p, 1e-9 * w.p);
          EXPECT_NEAR(w.u, prev.u, 1e-9 * (std::abs(w.u) + 1));
        } else {
          const double pm1 = prev.p + m1 * (prev.u - s), pm2 = w.p + m2 * (w.u - s);
          EXPECT_NEAR(pm1, pm2, 2e-3 * std::max(pm1, pm2)) << s;
        }
      }
      prev = w;
    }
    EXPECT_EQ(prev.rho, t.right.rho);
  }
}

TEST(ExactRiemann, TangentialVelocityIsCarriedByTheContact) {
  Primitive L = kToro[0].left, R = kToro[0].right;
  L.v = 3.0, R.v = -1.5;
  const ExactRiemann rs(L, R, kAir);
  EXPECT_EQ(rs.sample(rs.u_star() - 1e-9).v, 3.0);
  EXPECT_EQ(rs.sample(rs.u_star() + 1e-9).v, -1.5);
  EXPECT_EQ(rs.sample(-10.0).v, 3.0);
  EXPECT_EQ(rs.sample(10.0).v, -1.5);
  // v does not change the star state
  EXPECT_EQ(rs.p_star(), ExactRiemann(kToro[0].left, kToro[0].right, kAir).p_star());
}

TEST(ExactRiemann, EqualStatesExitAtOnce) {
  const Primitive w{0.7, 0.3, 0.1, 2.0};
  const RiemannSolution s = solve_riemann(w, w, kAir);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.p_star, w.p);
  EXPECT_EQ(s.u_star, w.u);
  const Primitive m = s.sample(0.0, kAir);
  EXPECT_DOUBLE_EQ(m.rho, w.rho);
  EXPECT_DOUBLE_EQ(m.p, w.p);
}

TEST(ExactRiemann, VacuumThrowsWithBothStates) {
  const Primitive L{1.0, -5.0, 0.0, 0.4}, R{1.0, 5.0, 0.0, 0.4};
  try {
    const ExactRiemann rs(L, R, kAir);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vacuum"), std::string::npos) << what;
    EXPECT_NE(what.find("u=-5"), std::string::npos) << what;
    EXPECT_NE(what.find("u=5"), std::string::npos) << what;
  }
  EXPECT_THROW(ExactRiemann(Primitive{-1.0, 0.0, 0.0, 1.0}, R, kAir), std::domain_error);
  EXPECT_THROW(ExactRiemann(L, Primitive{1.0, 0.0, 0.0, 0.0}, kAir), std::domain_error);
  // the non-throwing solver samples the vacuum solution (Toro 4.6.3): vacuum in the middle
  const RiemannSolution s = solve_riemann(L, R, kAir);
  ASSERT_TRUE(s.vacuum);
  EXPECT_EQ(s.sample(0.0, kAir).rho, 0.0);
  EXPECT_EQ(s.sample(0.0, kAir).p, 0.0);
  EXPECT_EQ(s.sample(-100.0, kAir).rho, 1.0);
  const double c = kAir.sound_speed(1.0, 0.4);
  const Primitive fan = s.sample(-5.0 + 0.5 * c, kAir);  // inside the left fan
  EXPECT_GT(fan.rho, 0.0);
  EXPECT_LT(fan.rho, 1.0);
  EXPECT_NEAR(fan.u + 2.0 * kAir.sound_speed(fan.rho, fan.p) / 0.4, -5.0 + 2.0 * c / 0.4, 1e-12);
}

TEST(ExactRiemann, NearVacuumStaysFinite) {
  // Toro test 2 made stronger, just short of the vacuum condition u_R - u_L < 2 (c_L + c_R)/(g-1)
  const double c = kAir.sound_speed(1.0, 0.4);
  const double u = 0.999 * 2.0 * c / 0.4;
  const ExactRiemann rs(Primitive{1.0, -u, 0.0, 0.4}, Primitive{1.0, u, 0.0, 0.4}, kAir);
  EXPECT_GT(rs.p_star(), 0.0);
  EXPECT_LT(rs.p_star(), 1e-8);
  EXPECT_NEAR(rs.u_star(), 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(rs.sample(0.0).rho));
}

}  // namespace
}  // namespace thinfsi::fluid