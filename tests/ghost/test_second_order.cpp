// The second-order ghost values (GhostOptions::order = 2, docs/method.md section 3, "Second-order
// ghost values") and the tip treatment of the load (the same section): the observed order of the
// surface pressure on a smooth field, the consistency of eq. (23) with the linear extrapolation,
// the tip samples, and the constant ghost values at the tips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <tuple>

#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "ghost/plate.hpp"

namespace {

using thinfsi::fluid::Primitive;
using thinfsi::ghost::Vec2;

std::unique_ptr<thinfsi::fluid::Solver> solver(int n) {
  thinfsi::fluid::Grid g;
  g.nx = g.ny = n, g.dx = g.dy = 1.0 / n;
  thinfsi::fluid::Boundaries bc;
  bc.left.kind = bc.right.kind = bc.bottom.kind = bc.top.kind = thinfsi::fluid::BcKind::kPeriodic;
  thinfsi::fluid::SolverOptions opt;
  opt.threads = 1;
  auto s = std::make_unique<thinfsi::fluid::Solver>(g, thinfsi::fluid::Gas{}, bc, opt);
  s->set_initial([](double, double) { return Primitive{1, 0, 0, 1}; });
  return s;
}

// A straight rod through (0.5, 0.5) at 30 degrees across the whole domain (no tip in it), of
// thickness h / 2.
thinfsi::ghost::Rod spanning_rod(double h) {
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  thinfsi::ghost::Rod r;
  r.points = {{0.5 - 1.2 * c, 0.5 - 1.2 * s}, {0.5 + 1.2 * c, 0.5 + 1.2 * s}};
  r.thickness = 0.5 * h;
  return r;
}

// A smooth pressure on each side, of the distance psi from the centerline (positive on the +
// side) and the arc length xi along it: what a curved flow gives next to a wall.
double p_plus(double psi, double xi) {
  return 2.0 + 0.6 * psi + 1.5 * psi * psi + 0.2 * xi;
}
double p_minus(double psi, double xi) {
  return 1.0 - 0.8 * psi + 0.9 * std::sin(3 * psi) * (1 + xi);
}

// Largest error of the face pressures against the exact surface values p(+-h_s/2) at points of
// the middle of the rod, with ghost values of the given order from the exact real values.
double surface_error(int n, int order) {
  auto s = solver(n);
  const double h = 1.0 / n;
  const thinfsi::ghost::Rod rod = spanning_rod(h);
  thinfsi::ghost::GhostOptions opt;
  opt.order = order;
  thinfsi::ghost::GhostFluid gf(*s, rod, opt);
  const Vec2 o{0.5, 0.5}, t = rod.tangent(0), nn = rod.normal(0);
  const thinfsi::fluid::Grid& g = s->grid();
  std::vector<Primitive> real(gf.band().size());
  for (std::size_t b = 0; b < real.size(); ++b) {
    const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
    const Vec2 x{g.xc(c.i), g.yc(c.j)};
    const double psi = thinfsi::ghost::dot(x - o, nn), xi = thinfsi::ghost::dot(x - o, t);
    real[b] = {1, 0, 0, c.sign > 0 ? p_plus(psi, xi) : p_minus(psi, xi)};
  }
  gf.extrapolate_from(real);
  const double hr = 0.5 * rod.thickness;
  double err = 0;
  for (int k = -20; k <= 20; ++k) {
    const double xi = 0.3 * k / 20.0;
    const thinfsi::ghost::FacePressures fp = gf.face_pressures(o + xi * t, nn);
    err = std::max(
        {err, std::abs(fp.p_plus - p_plus(hr, xi)), std::abs(fp.p_minus - p_minus(-hr, xi))});
  }
  return err;
}

}  // namespace

// The surface pressure of a smooth field that varies along the normal: first order with the
// constant extrapolation (the paper's), second order with the linear one.
TEST(SecondOrder, SurfacePressureOfASmoothFieldConvergesAtSecondOrder) {
  const int grids[] = {40, 80, 160};
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k)
    e1[k] = surface_error(grids[k], 1), e2[k] = surface_error(grids[k], 2);
  for (int k = 0; k < 3; ++k)
    std::printf("n = %d: surface pressure error %.3e (order 1), %.3e (order 2)\n", grids[k], e1[k],
                e2[k]);
  for (int k = 1; k < 3; ++k) {
    const double r1 = std::log2(e1[k - 1] / e1[k]), r2 = std::log2(e2[k - 1] / e2[k]);
    std::printf("observed rate %.2f (order 1), %.2f (order 2)\n", r1, r2);
    EXPECT_LT(r1, 1.3) << "the constant extrapolation is first order";
    EXPECT_GT(r2, 1.8) << "the linear extrapolation is second order";
  }
  EXPECT_LT(e2[2], 0.1 * e1[2]);
}

// Eq. (23) with the linear extrapolation: a velocity field whose normal component is linear in
// psi and equals the rod's at the + face (psi = h_s / 2) has the mirror image of its own linear
// continuation, so the ghost cells get that continuation itself; with the constant
// extrapolation they get 2 v_S . n - u_n(fluid) instead.
TEST(SecondOrder, VelocityReconstructionContinuesALinearWallField) {
  const int n = 64;
  auto s = solver(n);
  thinfsi::ghost::Rod rod = spanning_rod(1.0 / n);
  const Vec2 vs{0.05, -0.1};
  rod.velocity = {vs, vs};
  thinfsi::ghost::GhostOptions opt;
  opt.order = 2;
  thinfsi::ghost::GhostFluid gf(*s, rod, opt);
  const Vec2 o{0.5, 0.5}, t = rod.tangent(0), nn = rod.normal(0);
  const double hr = 0.5 * rod.thickness, vsn = thinfsi::ghost::dot(vs, nn);
  auto velocity = [&](double psi) {  // u_n = v_S . n + 0.4 (psi - h_s / 2), u_t = 0.3 + 0.2 psi
    const double un = vsn + 0.4 * (psi - hr), ut = 0.3 + 0.2 * psi;
    return un * nn + ut * t;
  };
  const thinfsi::fluid::Grid& g = s->grid();
  std::vector<Primitive> real(gf.band().size());
  for (std::size_t b = 0; b < real.size(); ++b) {
    const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
    const Vec2 v = velocity(thinfsi::ghost::dot(Vec2{g.xc(c.i), g.yc(c.j)} - o, nn));
    real[b] = {1, v.x, v.y, 1};
  }
  gf.extrapolate_from(real);
  int checked = 0;
  for (std::size_t b = 0; b < real.size(); ++b) {
    const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
    if ((c.sign > 0 && !c.covered()) || c.i < 12 || c.j < 12 || c.i >= n - 12 || c.j >= n - 12)
      continue;
    const double psi = thinfsi::ghost::dot(Vec2{g.xc(c.i), g.yc(c.j)} - o, nn);
    if (psi < hr - 2.0 / n) continue;  // the ghost cells within two cells of the face
    const Primitive q = gf.ghost(b, 1);
    const Vec2 e = velocity(psi);
    EXPECT_NEAR(q.u, e.x, 1e-9) << c.i << ' ' << c.j;
    EXPECT_NEAR(q.v, e.y, 1e-9) << c.i << ' ' << c.j;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// The tip treatment: within a window of arc length a = min(tip_cells h, L / 4) from a tip each
// face takes the least-squares line through its pressures over [a, 2 a] from that tip, extended to
// the query: exact for a pressure linear along the face (the + face), a close fit of a curved one
// (the - face); the query's + face is the one its normal points to; elsewhere, and with tip_cells
// = 0, the samples themselves.
TEST(SecondOrder, TipWindowsTakeTheLineThroughTheNextWindow) {
  const int n = 100;
  auto s = solver(n);
  thinfsi::ghost::Rod rod;
  rod.points = {{0.1, 0.5}, {0.5, 0.5}, {0.9, 0.5}};  // + side above, L = 0.8
  rod.thickness = 0.5 / n;
  thinfsi::ghost::GhostOptions opt = thinfsi::ghost::ghost_options_of_order(2);
  EXPECT_EQ(opt.tip_cells, thinfsi::ghost::kTipCells);
  opt.tip_growth_power = 0, opt.tip_growth_cells = 0;  // tip_cells cells (growth: the next test)
  thinfsi::ghost::GhostFluid gf(*s, rod, opt);
  const double a = thinfsi::ghost::kTipCells / n;
  EXPECT_DOUBLE_EQ(gf.tip_window(), a);
  const thinfsi::fluid::Grid& g = s->grid();
  std::vector<Primitive> real(gf.band().size());
  for (std::size_t b = 0; b < real.size(); ++b) {
    const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
    const double x = g.xc(c.i);
    real[b] = {1, 0, 0, c.sign > 0 ? 1 + x : 3 - x * x};
  }
  gf.extrapolate_from(real);
  const Vec2 up{0, 1}, down{0, -1};
  for (double x : {0.1, 0.11, 0.1 + 0.5 * a, 0.1 + 0.99 * a, 0.9 - 0.5 * a, 0.9}) {
    const auto in = gf.load_pressures({x, 0.5}, up);
    EXPECT_NEAR(in.p_plus, 1 + x, 1e-12) << x;
    // the line through -x^2 at five points over the next window errs by 2.125 a^2 |p''| / 2 at
    // the tip (1.5 a |p'| more for the constant p(a))
    EXPECT_NEAR(in.p_minus, 3 - x * x, 2.2 * a * a) << x;
    const auto flipped = gf.load_pressures({x, 0.5}, down);  // the query's + face is below
    EXPECT_DOUBLE_EQ(flipped.p_plus, in.p_minus) << x;
    EXPECT_DOUBLE_EQ(flipped.p_minus, in.p_plus) << x;
  }
  for (double x : {0.1 + 1.01 * a, 0.4, 0.5, 0.7, 0.9 - 1.01 * a}) {
    const auto mid = gf.load_pressures({x, 0.5}, up), fp = gf.face_pressures({x, 0.5}, up);
    EXPECT_EQ(mid.p_plus, fp.p_plus) << x;
    EXPECT_EQ(mid.p_minus, fp.p_minus) << x;
  }
  // a short rod: the window is a quarter of it
  thinfsi::ghost::Rod short_rod = rod;
  short_rod.points = {{0.3, 0.5}, {0.5, 0.5}};
  thinfsi::ghost::GhostFluid short_gf(*s, short_rod, opt);
  EXPECT_DOUBLE_EQ(short_gf.tip_window(), 0.05);
  thinfsi::ghost::GhostFluid plain(*s, rod);  // order 1: no tip treatment
  plain.extrapolate_from(real);
  EXPECT_EQ(plain.load_pressures({0.21, 0.5}, up).p_plus,
            plain.face_pressures({0.21, 0.5}, up).p_plus);
}

// The window grows as the square root of the cells along the rod above kTipReferenceCells (12,
// 16.97, 24, 33.94 cells at 50, 100, 200, 400 cells a rod), and stays at tip_cells on coarser
// grids; at most a quarter of the rod. The law before 2026-12-18 (power 0, 4 cells per halving of
// h: 12, 16, 20, 24) is still there to compare with.
TEST(SecondOrder, TipWindowGrowsAsTheSquareRootOfTheCellsAlongTheRod) {
  const thinfsi::ghost::GhostOptions opt = thinfsi::ghost::ghost_options_of_order(2);
  EXPECT_EQ(opt.tip_growth_power, thinfsi::ghost::kTipGrowthPower);
  EXPECT_EQ(opt.tip_growth_cells, thinfsi::ghost::kTipGrowthCells);
  EXPECT_EQ(thinfsi::ghost::ghost_options_of_order(1).tip_growth_power, 0.0);
  EXPECT_EQ(thinfsi::ghost::ghost_options_of_order(1).tip_growth_cells, 0.0);
  thinfsi::ghost::GhostOptions before = opt;
  before.tip_growth_power = 0, before.tip_growth_cells = 4;
  for (const auto& [n, cells, cells_before] : {std::tuple{100, 12.0, 12.0},
                                               {200, 12 * std::sqrt(2.0), 16.0},
                                               {400, 24.0, 20.0},
                                               {800, 24 * std::sqrt(2.0), 24.0}}) {
    auto s = solver(n);
    thinfsi::ghost::Rod rod;
    rod.points = {{0.25, 0.5}, {0.75, 0.5}};  // L = 0.5: 50 cells a rod on 100 x 100
    rod.thickness = 0.5 / n;
    EXPECT_NEAR(thinfsi::ghost::GhostFluid(*s, rod, opt).tip_window() * n, cells, 1e-9) << n;
    EXPECT_NEAR(thinfsi::ghost::GhostFluid(*s, rod, before).tip_window() * n, cells_before, 1e-9)
        << n;
  }
  auto coarse = solver(40);  // 20 cells a rod: tip_cells, which is more than a quarter of it
  thinfsi::ghost::Rod rod;
  rod.points = {{0.25, 0.5}, {0.75, 0.5}};
  rod.thickness = 0.5 / 40;
  EXPECT_DOUBLE_EQ(thinfsi::ghost::GhostFluid(*coarse, rod, opt).tip_window(), 0.125);
}

// The limiter of the normal derivative is a continuous function of the data: the plate at Mach
// 2.5 and 10 degrees (the project's domain, 85 x 50) reaches the steady criterion with order 2
// soon after t = 2, where a hard switch at a factor 2 kept the lift flickering by 3e-4 (the rate
// 4e-4 per unit time at t = 8, no steady state by t = 40); the lift within 1 % with the tip
// treatment (0.09 %).
TEST(SecondOrder, PlateAtMachTwoPointFiveBecomesSteady) {
  thinfsi::ghost::PlateSetup s;
  s.mach = 2.5, s.alpha_deg = 10, s.ghost_order = 2;
  s.tol = 2e-4, s.max_time = 6, s.threads = 1;
  const thinfsi::ghost::PlateResult r = thinfsi::ghost::run_plate(s);
  std::printf(
      "plate Mach 2.5, 10 deg, 85x50, order 2: lift %.5f (exact %.5f, %.3f %%), t %.2f, "
      "rate %.2e\n",
      r.lift, r.lift_exact, r.lift_error_pct, r.time, r.rate);
  EXPECT_TRUE(r.steady) << "rate " << r.rate << " at t " << r.time;
  EXPECT_LT(r.time, 3.0);
  EXPECT_LT(r.lift_error_pct, 1.0) << r.lift;  // the tip treatment (order 1: 3.9 %)
  EXPECT_NEAR(r.p_windward / r.exact.p_windward, 1.0, 1e-3);
  EXPECT_NEAR(r.p_leeward / r.exact.p_leeward, 1.0, 1e-3);
}

// Constant ghost values within kTipCells of a tip (GhostOptions::tip_constant_cells): at 18
// degrees and Mach 1.8 the flow behind the windward shock is at M = 1.08; with the linear ghost
// values up to the leading edge the fluid that passes the tip leaves it with more entropy, and a
// layer of cells along the windward face falls to M 0.93-0.99 (45 subsonic cells at t = 2.5 on
// 85 x 50, the domain down to y = -2 where the shock leaves on the right). Through that subsonic
// layer the outflow boundaries reach the face: the lift swung by 0.2 % until t = 20 and its steady
// value moved by 0.06 % with the domain (docs/validation.md, "The slow swing"). With the constant
// values at the tips the field has no subsonic cell, as with order 1.
TEST(SecondOrder, WindwardFaceAtEighteenDegreesStaysSupersonic) {
  auto subsonic = [](double tip_constant_cells) {
    thinfsi::ghost::PlateSetup s;
    s.extra_below = 2 * s.ny, s.ghost_order = 2, s.tip_constant_cells = tip_constant_cells;
    s.tol = 0, s.max_time = 2.5, s.threads = 1;
    const thinfsi::ghost::PlateResult r = thinfsi::ghost::run_plate(s);
    const auto n =
        std::count_if(r.field_mach.begin(), r.field_mach.end(), [](double m) { return m < 1.0; });
    std::printf("order 2, constant within %g cells of the tips: %ld subsonic cells, lift %.5f\n",
                tip_constant_cells, long(n), r.lift);
    return n;
  };
  EXPECT_GT(subsonic(0.0), 20) << "the linear values up to the tip leave a subsonic layer";
  EXPECT_EQ(subsonic(-1.0), 0) << "the default for order 2: kTipCells";
  EXPECT_EQ(thinfsi::ghost::ghost_options_of_order(2).tip_constant_cells,
            thinfsi::ghost::kTipCells);
  EXPECT_EQ(thinfsi::ghost::ghost_options_of_order(1).tip_constant_cells, 0.0);
}
