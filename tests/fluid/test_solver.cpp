// Properties of the discretisation that hold exactly: conservation with periodic boundaries,
// mirror symmetry, independence of the thread count, x/y equivalence, and clear failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

Boundaries all(BcKind kind) {
  SideBc s{kind, {}};
  return {s, s, s, s};
}

// A lumpy smooth-plus-discontinuous state that exercises every wave family.
Primitive lumpy(double x, double y) {
  const double r2 = (x - 0.4) * (x - 0.4) + (y - 0.55) * (y - 0.55);
  return {1.0 + 0.5 * std::exp(-20 * r2) + (x + y > 1.1 ? 0.3 : 0.0), 0.3 * std::sin(6 * y),
          -0.2 * std::cos(5 * x), 1.0 + (r2 < 0.04 ? 2.0 : 0.0)};
}

Grid unit_grid(int nx, int ny) {
  return {nx, ny, 0.0, 0.0, 1.0 / nx, 1.0 / ny};
}

class EveryFlux : public ::testing::TestWithParam<FluxKind> {};

TEST_P(EveryFlux, ConservesMassMomentumEnergyToRoundOffWithPeriodicBoundaries) {
  Solver s(unit_grid(40, 32), Gas{}, all(BcKind::kPeriodic), {GetParam(), 0.5});
  s.set_initial(lumpy);
  const Conserved before = s.totals();
  for (int n = 0; n < 40; ++n)
    s.step(s.stable_dt());
  const Conserved after = s.totals();
  EXPECT_NEAR(after.rho, before.rho, 1e-13 * std::abs(before.rho));
  EXPECT_NEAR(after.mu, before.mu, 1e-13 * (std::abs(before.mu) + before.rho));
  EXPECT_NEAR(after.mv, before.mv, 1e-13 * (std::abs(before.mv) + before.rho));
  EXPECT_NEAR(after.E, before.E, 1e-13 * std::abs(before.E));
}

// totals() and last_relative_change() against the same sums taken cell by cell here.
TEST(Solver, SumsTheFieldAndItsLastChangeOverTheInteriorCells) {
  const Grid g = unit_grid(23, 17);
  Solver s(g, Gas{}, all(BcKind::kPeriodic), {flux_kind<HllcFlux>, 0.5, CflForm::kSum, 2});
  s.set_initial(lumpy);
  EXPECT_EQ(s.last_relative_change(), 0);  // no step yet
  const Field4 before = s.state();
  s.step(s.stable_dt());
  Conserved direct;
  double change = 0, total = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      direct += s.state().cons(i, j);
      change += std::abs(s.state().cons(i, j).rho - before.cons(i, j).rho);
      total += before.cons(i, j).rho;
    }
  direct = g.cell_volume() * direct;
  const Conserved t = s.totals();
  EXPECT_NEAR(t.rho, direct.rho, 1e-14 * std::abs(direct.rho));
  EXPECT_NEAR(t.mu, direct.mu, 1e-14 * direct.rho);
  EXPECT_NEAR(t.mv, direct.mv, 1e-14 * direct.rho);
  EXPECT_NEAR(t.E, direct.E, 1e-14 * std::abs(direct.E));
  EXPECT_GT(change, 0);
  EXPECT_NEAR(s.last_relative_change(), change / total, 1e-12 * change / total);
}

TEST_P(EveryFlux, KeepsMirrorSymmetryExactly) {
  // Symmetric about x = 1/2: rho(x) = rho(1 - x), u(x) = -u(1 - x). Walls left and right.
  const int n = 48;
  Solver s(unit_grid(n, n), Gas{}, all(BcKind::kWall), {GetParam(), 0.5});
  // Set by cell index so that mirrored cells hold bitwise mirrored states.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int m = std::min(i, n - 1 - i);  // distance from the nearer wall, in cells
      const double d = (n / 2 - m - 0.5) / n, y = (j + 0.5) / n;
      const double sign = i < n / 2 ? 1.0 : -1.0;
      s.state().set_cons(i, j,
                         to_conserved({1.0 + (d < 0.2 ? 1.0 : 0.0) + 0.1 * y, sign * 0.5 * d,
                                       0.2 * std::sin(3 * y), d < 0.1 && y < 0.5 ? 10.0 : 1.0},
                                      Gas{}));
    }
  for (int k = 0; k < 30; ++k)
    s.step(s.stable_dt());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n / 2; ++i) {
      const Primitive a = s.primitive(i, j), b = s.primitive(n - 1 - i, j);
      ASSERT_EQ(a.rho, b.rho) << "cell " << i << ", " << j;
      ASSERT_EQ(a.u, -b.u) << "cell " << i << ", " << j;
      ASSERT_EQ(a.v, b.v) << "cell " << i << ", " << j;
      ASSERT_EQ(a.p, b.p) << "cell " << i << ", " << j;
    }
}

// The state, and the whole-field sums (parallel over rows, rows added in order).
TEST_P(EveryFlux, GivesBitwiseTheSameAnswerOnOneAndTwoThreads) {
  Field4 results[2];
  Conserved totals[2];
  double change[2];
  for (int t = 1; t <= 2; ++t) {
    Solver s(unit_grid(37, 29), Gas{}, all(BcKind::kPeriodic), {GetParam(), 0.5, CflForm::kSum, t});
    s.set_initial(lumpy);
    for (int k = 0; k < 10; ++k)
      s.step(s.stable_dt());
    results[t - 1] = s.state();
    totals[t - 1] = s.totals(), change[t - 1] = s.last_relative_change();
  }
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(results[0].c[std::size_t(k)], results[1].c[std::size_t(k)]);
  EXPECT_EQ(totals[0].rho, totals[1].rho);
  EXPECT_EQ(totals[0].mu, totals[1].mu);
  EXPECT_EQ(totals[0].mv, totals[1].mv);
  EXPECT_EQ(totals[0].E, totals[1].E);
  EXPECT_EQ(change[0], change[1]);
  EXPECT_GT(change[0], 0);
}

TEST_P(EveryFlux, TreatsXAndYAlike) {
  // The same problem transposed gives the transposed answer, bit for bit (this needs
  // -ffp-contract=off: with FMA, a*b + c*d and c*d + a*b round differently).
  const int nx = 30, ny = 20;
  Solver a(unit_grid(nx, ny), Gas{}, all(BcKind::kPeriodic), {GetParam(), 0.5});
  Solver b(unit_grid(ny, nx), Gas{}, all(BcKind::kPeriodic), {GetParam(), 0.5});
  a.set_initial(lumpy);
  b.set_initial([](double x, double y) {
    const Primitive w = lumpy(y, x);
    return Primitive{w.rho, w.v, w.u, w.p};
  });
  for (int k = 0; k < 10; ++k) {
    const double dt = a.stable_dt();
    ASSERT_EQ(dt, b.stable_dt());
    a.step(dt), b.step(dt);
  }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Primitive wa = a.primitive(i, j), wb = b.primitive(j, i);
      ASSERT_EQ(wa.rho, wb.rho);
      ASSERT_EQ(wa.u, wb.v);
      ASSERT_EQ(wa.v, wb.u);
      ASSERT_EQ(wa.p, wb.p);
    }
}

INSTANTIATE_TEST_SUITE_P(Fluxes, EveryFlux, ::testing::ValuesIn(kAllFluxKinds),
                         [](const auto& flux) { return std::string(flux_name(flux.param)); });

TEST(Solver, UniformFlowStaysUniformWithInflowAndOutflow) {
  const Primitive w{1.293, 680.0, 0.0, 101325.0};
  Boundaries bc = all(BcKind::kOutflow);
  bc.left = {BcKind::kInflow, w};
  Solver s(unit_grid(20, 10), Gas{}, bc, {flux_kind<RoeFlux>, 0.8});
  s.set_initial([&](double, double) { return w; });
  for (int k = 0; k < 20; ++k)
    s.step(s.stable_dt());
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) {
      EXPECT_NEAR(s.primitive(i, j).rho, w.rho, 1e-12);
      EXPECT_NEAR(s.primitive(i, j).u, w.u, 1e-9);
      EXPECT_NEAR(s.primitive(i, j).p, w.p, 1e-6);
    }
}

TEST_P(EveryFlux, BoundaryOutflowClosesTheBalanceOfEveryConservedQuantity) {
  // Inflow left, outflow right and top, a wall below: whatever crosses the boundary is reported,
  // and the totals change by exactly that (to round-off).
  Boundaries bc = all(BcKind::kOutflow);
  bc.left = {BcKind::kInflow, {1.4, 1.5, 0.2, 1.2}};
  bc.bottom.kind = BcKind::kWall;
  Solver s(unit_grid(40, 30), Gas{}, bc, {GetParam(), 0.5, CflForm::kSum, 2});
  s.set_initial(lumpy);
  for (int n = 0; n < 30; ++n) {
    const Conserved before = s.totals();
    s.step(s.stable_dt());
    const Conserved change = s.totals() - before, out = s.last_boundary_outflow();
    // round-off of the sums over 1200 cells: 1e-13 of the totals
    const double tol = 1e-13 * (std::abs(before.rho) + std::abs(before.E));
    ASSERT_NEAR(change.rho, -out.rho, tol) << "step " << n;
    ASSERT_NEAR(change.mu, -out.mu, tol) << "step " << n;
    ASSERT_NEAR(change.mv, -out.mv, tol) << "step " << n;
    ASSERT_NEAR(change.E, -out.E, tol) << "step " << n;
  }
  EXPECT_GT(std::abs(s.last_boundary_outflow().rho), 1e-4);  // something did cross
}

TEST(Solver, NamesTheCellTimeAndStepOfANonPhysicalState) {
  // Two strong streams colliding at CFL 1 with the max form of the limit blow up; the error says
  // where and when instead of leaving NaNs in the field.
  Solver s(unit_grid(20, 20), Gas{}, all(BcKind::kWall), {flux_kind<RoeFlux>, 1.0, CflForm::kMax});
  s.set_initial([](double x, double) { return Primitive{1.0, x < 0.5 ? 50.0 : -50.0, 0.0, 1e-3}; });
  try {
    for (int k = 0; k < 200; ++k)
      s.step(0.05);
    FAIL() << "expected a NonPhysicalState";
  } catch (const NonPhysicalState& e) {
    EXPECT_NE(std::string(e.what()).find("non-physical state in cell"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
    EXPECT_GE(e.i(), 0);
    EXPECT_LT(e.i(), 20);
  }
}

TEST(Solver, RefusesBadParametersWithReasons) {
  EXPECT_THROW(Solver(unit_grid(0, 10), Gas{}, all(BcKind::kOutflow), {}), std::invalid_argument);
  EXPECT_THROW(Solver(unit_grid(10, 10), Gas{1.0}, all(BcKind::kOutflow), {}),
               std::invalid_argument);
  EXPECT_THROW(Solver(unit_grid(10, 10), Gas{}, all(BcKind::kOutflow), {flux_kind<RoeFlux>, 1.5}),
               std::invalid_argument);
  Boundaries bc = all(BcKind::kOutflow);
  bc.left.kind = BcKind::kPeriodic;
  try {
    Solver(unit_grid(10, 10), Gas{}, bc, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("periodic sides come in pairs"), std::string::npos);
  }
}

}  // namespace
}  // namespace thinfsi::fluid