// The time integrators of SolverOptions::time_integrator (solver.hpp): the paper's midpoint RK2
// (the default), SSP RK2 (Heun) and SSP RK3 (Shu-Osher). Each must
//  - give the same bits with and without a (passive) stage hook, on 1 and 3 threads, as the
//    midpoint RK2 does (the fused update and the separate one run the same formula);
//  - close the balance totals(n+1) = totals(n) - last_boundary_outflow() to round-off, which
//    checks the stages' weights in the step's outflow;
//  - converge in time at its order: on a fixed grid, with the solutions at dt, dt/2 and dt/8,
//    log2(|U_dt - U_dt/8| / |U_dt/2 - U_dt/8|) is near 2 for the RK2 schemes, near 3 for RK3
//    (the spatial error is the same in all three and drops out of the differences).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

class PassiveHook : public StageHook {
 public:
  void before_fluxes(const Grid&, const Field4&) override {}
  void correct_residual(const Grid&, const Field4&, Field4&) override {}
};

Boundaries all(BcKind kind) {
  SideBc s{kind, {}};
  return {s, s, s, s};
}

// A smooth lump of density and pressure in a shear flow: every wave family, no shock early on.
Primitive lump(double x, double y) {
  const double r2 = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5);
  return {1.0 + 0.3 * std::exp(-30 * r2), 0.4 + 0.2 * std::sin(2 * std::numbers::pi * y),
          -0.3 + 0.1 * std::cos(2 * std::numbers::pi * x), 1.0 + 0.4 * std::exp(-30 * r2)};
}

SolverOptions options(TimeIntegrator t, int threads) {
  SolverOptions o;
  o.cfl = 0.5, o.threads = threads, o.time_integrator = t;
  return o;
}

class TimeIntegrators : public ::testing::TestWithParam<TimeIntegrator> {};

TEST_P(TimeIntegrators, GiveTheSameBitsWithAndWithoutAHookOnAnyThreadCount) {
  const Grid g{29, 23, 0.0, 0.0, 1.0 / 29, 1.0 / 23};
  Solver separate(g, Gas{}, all(BcKind::kOutflow), options(GetParam(), 1));
  PassiveHook hook;
  separate.set_stage_hook(&hook);
  separate.set_initial(lump);
  std::vector<double> dts;
  for (int k = 0; k < 6; ++k)
    dts.push_back(separate.stable_dt()), separate.step(dts.back());
  for (int threads : {1, 3}) {
    Solver fused(g, Gas{}, all(BcKind::kOutflow), options(GetParam(), threads));
    fused.set_initial(lump);
    for (double dt : dts)
      fused.step(dt);
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_EQ(fused.state().c[k], separate.state().c[k]) << "threads " << threads;
    EXPECT_EQ(fused.last_boundary_outflow().E, separate.last_boundary_outflow().E);
  }
}

TEST_P(TimeIntegrators, CloseTheBalanceWithTheBoundaryOutflow) {
  const Grid g{40, 40, 0.0, 0.0, 1.0 / 40, 1.0 / 40};
  // A wall on the left and outflow elsewhere: a net outflow of mass, which the stages' weights
  // must sum right.
  const SideBc open{BcKind::kOutflow, {}}, wall{BcKind::kWall, {}};
  Solver s(g, Gas{}, {wall, open, open, open}, options(GetParam(), 1));
  s.set_initial(lump);
  for (int k = 0; k < 10; ++k) {
    const Conserved before = s.totals();
    s.step(s.stable_dt());
    const Conserved after = s.totals(), out = s.last_boundary_outflow();
    EXPECT_NEAR(after.rho, before.rho - out.rho, 1e-13 * std::abs(before.rho)) << "step " << k;
    EXPECT_NEAR(after.mu, before.mu - out.mu, 1e-13 * std::abs(before.E)) << "step " << k;
    EXPECT_NEAR(after.mv, before.mv - out.mv, 1e-13 * std::abs(before.E)) << "step " << k;
    EXPECT_NEAR(after.E, before.E - out.E, 1e-13 * std::abs(before.E)) << "step " << k;
    ASSERT_GT(std::abs(out.rho), 1e-4) << "the flow must cross the boundary for the check to bite";
  }
}

Field4 advance(TimeIntegrator t, int steps, double t_end) {
  const Grid g{32, 32, 0.0, 0.0, 1.0 / 32, 1.0 / 32};
  Solver s(g, Gas{}, all(BcKind::kPeriodic), options(t, 1));
  s.set_initial(lump);
  for (int k = 0; k < steps; ++k)
    s.step(t_end / steps);
  return s.state();
}

double l1_difference(const Field4& a, const Field4& b) {
  double d = 0;
  for (int j = 0; j < a.ext.ny; ++j)
    for (int i = 0; i < a.ext.nx; ++i)
      d += std::abs(a.c[0][a.ext.idx(i, j)] - b.c[0][b.ext.idx(i, j)]);
  return d / (a.ext.nx * a.ext.ny);
}

TEST_P(TimeIntegrators, ConvergeInTimeAtTheirOrder) {
  // dt = 0.01 is CFL 0.7 in the sum form on this grid (max of (|u| + c)/dx + (|v| + c)/dy: 70).
  const double t_end = 0.2;
  const Field4 coarse = advance(GetParam(), 20, t_end), half = advance(GetParam(), 40, t_end),
               fine = advance(GetParam(), 160, t_end);
  const double order = std::log2(l1_difference(coarse, fine) / l1_difference(half, fine));
  std::printf("[ time ] %s: observed order in time %.2f\n", time_integrator_name(GetParam()),
              order);
  if (GetParam() == TimeIntegrator::kSspRK3) {
    EXPECT_GT(order, 2.6);
  } else {
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.6);
  }
}

TEST(TimeIntegratorNames, ParseTheirNamesAndRejectOthers) {
  for (TimeIntegrator t :
       {TimeIntegrator::kMidpointRK2, TimeIntegrator::kSspRK2, TimeIntegrator::kSspRK3})
    EXPECT_EQ(parse_time_integrator(time_integrator_name(t)), t);
  EXPECT_EQ(SolverOptions{}.time_integrator, TimeIntegrator::kMidpointRK2);
  try {
    parse_time_integrator("rk4");
    FAIL() << "rk4 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'rk4'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ssp_rk3"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Each, TimeIntegrators,
                         ::testing::Values(TimeIntegrator::kMidpointRK2, TimeIntegrator::kSspRK2,
                                           TimeIntegrator::kSspRK3),
                         [](const ::testing::TestParamInfo<TimeIntegrator>& p) {
                           return std::string(time_integrator_name(p.param));
                         });

}  // namespace
}  // namespace thinfsi::fluid
