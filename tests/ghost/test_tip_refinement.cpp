// The static refinement around the tips (ghost/tip_refinement.hpp): its two transfers are exact
// where they must be (a linear field), a free stream past a plate at zero incidence stays exact
// on every level, the refined plate is closer to the exact lift than the same base grid without
// the tip treatment, and a patch that does not fit is refused with its level named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "ghost/ghost_fluid.hpp"
#include "ghost/plate.hpp"
#include "ghost/tip_refinement.hpp"

namespace {

using thinfsi::fluid::Primitive;
using thinfsi::ghost::TipRefinement;

// A field whose conserved variables are linear in x and y (u and v constant): the bilinear
// interpolation and the mean of four children reproduce it to round-off.
Primitive linear(double x, double y) {
  return {1.0 + 0.3 * x - 0.2 * y, 2.0, 0.5, 0.7 + 0.1 * x + 0.25 * y};
}

// The plate of the 85 x 50 grid on [0, 1.7] x [0, 1], its solver, ghost fluid and refinement.
struct Composite {
  thinfsi::ghost::PlateSetup setup;
  thinfsi::fluid::Gas gas;
  std::unique_ptr<thinfsi::fluid::Solver> base;
  std::unique_ptr<thinfsi::ghost::GhostFluid> ghost;
  std::unique_ptr<TipRefinement> amr;
  thinfsi::ghost::Rod rod;

  Composite(double alpha, int levels, const std::function<Primitive(double, double)>& w0) {
    setup.alpha_deg = alpha, setup.threads = 1;
    thinfsi::fluid::Grid g;
    g.nx = 85, g.ny = 50, g.dx = 1.7 / 85, g.dy = 1.0 / 50;
    thinfsi::fluid::Boundaries bc;
    bc.left.kind = thinfsi::fluid::BcKind::kInflow, bc.left.inflow = w0(0, 0.5);
    thinfsi::fluid::SolverOptions opt;
    opt.threads = 1, opt.cfl = 0.5;
    base = std::make_unique<thinfsi::fluid::Solver>(g, gas, bc, opt);
    base->set_initial(w0);
    rod = thinfsi::ghost::plate_rod(setup);
    const thinfsi::ghost::GhostOptions go = thinfsi::ghost::ghost_options_of_order(2);
    ghost = std::make_unique<thinfsi::ghost::GhostFluid>(*base, rod, go);
    base->set_stage_hook(ghost.get());
    thinfsi::ghost::TipRefinementOptions ro;
    ro.levels = levels, ro.size = 0.12;
    amr = std::make_unique<TipRefinement>(*base, *ghost, rod, go, ro, w0);
  }
  // Whether cell centre (x, y) is farther than `d` from the rod's centerline.
  bool far(double x, double y, double d) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < rod.segments(); ++k) {
      const thinfsi::ghost::Vec2 p{x, y}, a = rod.points[k], b = rod.points[k + 1];
      const thinfsi::ghost::Vec2 c = rod.point_at(k, thinfsi::ghost::closest_parameter(p, a, b));
      best = std::min(best, thinfsi::ghost::norm(p - c));
    }
    return best > d;
  }
};

}  // namespace

// Every patch's margin and halo, filled from its parent, is the linear field at its own cell
// centres (away from the rod, where the values are real on both sides): the fill's cells are
// placed where they are.
TEST(TipRefinement, ProlongationIsExactForALinearField) {
  Composite c(10, 2, linear);
  ASSERT_EQ(c.amr->patches(), 4u);
  const int m = 4;  // TipRefinementOptions::margin
  auto ring = [&](const thinfsi::fluid::Grid& g, int i, int j) {
    return !(i >= m && i < g.nx - m && j >= m && j < g.ny - m);
  };
  for (std::size_t k = 0; k < c.amr->patches(); ++k) {  // the margins and halos spoilt
    thinfsi::fluid::Solver& s = c.amr->patch(k);
    const thinfsi::fluid::Grid& g = s.grid();
    for (int j = -2; j < g.ny + 2; ++j)
      for (int i = -2; i < g.nx + 2; ++i)
        if (ring(g, i, j)) s.state().c[0][s.state().ext.idx(i, j)] = 7.0;
  }
  c.amr->prolong();
  int checked = 0;
  for (std::size_t k = 0; k < c.amr->patches(); ++k) {
    const thinfsi::fluid::Solver& s = c.amr->patch(k);
    const thinfsi::fluid::Grid& g = s.grid();
    for (int j = -2; j < g.ny + 2; ++j)
      for (int i = -2; i < g.nx + 2; ++i) {
        if (!ring(g, i, j)) continue;
        if (!c.far(g.xc(i), g.yc(j), 0.13)) continue;  // the parents' stencils off the band
        EXPECT_NEAR(s.state().cons(i, j).rho, linear(g.xc(i), g.yc(j)).rho, 1e-13)
            << "patch " << k << " cell " << i << ", " << j;
        ++checked;
      }
  }
  EXPECT_GT(checked, 400);
}

// Each parent cell under a patch becomes the mean of its four children: the linear field at the
// parent's centre, whatever it held before.
TEST(TipRefinement, RestrictionIsTheMeanOfTheChildren) {
  Composite c(10, 2, linear);
  c.amr->refresh();  // the patches' ghost values (a step's end has them)
  thinfsi::fluid::Field4& U = c.base->state();
  for (double& v : U.c[0])
    v = 7.0;
  c.amr->restrict_to_parents();
  const thinfsi::fluid::Grid& g = c.base->grid();
  int checked = 0, untouched = 0;
  const thinfsi::fluid::Grid& p0 = c.amr->patch(0).grid();  // level 1 around the first tip
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.xc(i), y = g.yc(j);
      const bool under = x > p0.x0 + 4 * p0.dx && x < p0.x0 + (p0.nx - 4) * p0.dx &&
                         y > p0.y0 + 4 * p0.dy && y < p0.y0 + (p0.ny - 4) * p0.dy;
      if (!c.far(x, y, 0.03)) continue;  // children across the rod hold its ghost values
      if (under) {
        EXPECT_NEAR(U.cons(i, j).rho, linear(x, y).rho, 1e-13) << i << ", " << j;
        ++checked;
      } else if (U.cons(i, j).rho == 7.0) {
        ++untouched;
      }
    }
  EXPECT_GT(checked, 10);
  EXPECT_GT(untouched, 1000);  // cells under no patch are left alone
}

// A free stream along a plate at zero incidence is the exact solution (the ghost values are the
// stream itself): on the composite grid it stays the free stream to round-off in every cell of
// every level, after steps with the refluxing, restriction and fill at work.
TEST(TipRefinement, FreeStreamStaysExactOnEveryLevel) {
  const Primitive stream{1.0, 3.0, 0.0, 1.0 / 1.4};
  Composite c(0, 2, [&](double, double) { return stream; });
  for (int n = 0; n < 20; ++n)
    c.amr->step(c.base->stable_dt());
  double worst = 0;
  auto scan = [&](const thinfsi::fluid::Solver& s) {
    const thinfsi::fluid::Grid& g = s.grid();
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const Primitive w = s.primitive(i, j);
        worst = std::max({worst, std::abs(w.rho - stream.rho), std::abs(w.u - stream.u),
                          std::abs(w.v), std::abs(w.p - stream.p)});
      }
  };
  scan(*c.base);
  for (std::size_t k = 0; k < c.amr->patches(); ++k)
    scan(c.amr->patch(k));
  EXPECT_LT(worst, 1e-12);
}

// Mach 3 and 15 degrees on 85 x 50 (extended domain), to t = 4, without the tip treatment of the
// load: one level around each tip takes the lift error from 2.73 % to 1.59 % of the exact lift
// (docs/validation.md, "Refinement at the tips"), and the run becomes steady. It does not take it
// to the tip treatment's 0.34 %: what is left is the tip on the patch, and the wave the windward
// shock sends to the plate where it leaves the patch.
TEST(TipRefinement, OneLevelHalvesTheUntreatedTipError) {
  thinfsi::ghost::PlateSetup s;
  s.mach = 3, s.alpha_deg = 15, s.nx = 85, s.ny = 50, s.extra_below = 100;
  s.ghost_order = 2, s.tol = 0, s.max_time = 4, s.threads = 1;
  s.tip_cells = 0;
  const thinfsi::ghost::PlateResult plain = thinfsi::ghost::run_plate(s);
  s.refinement.levels = 1;
  const thinfsi::ghost::PlateResult refined = thinfsi::ghost::run_plate(s);
  EXPECT_EQ(refined.levels, 1);
  EXPECT_NEAR(plain.lift_error_pct, 2.73, 0.02);
  EXPECT_NEAR(refined.lift_error_pct, 1.59, 0.02);
  EXPECT_LT(refined.rate, 1e-5);
  // the leeward plateau: the base's smeared fan no longer reaches the middle of the chord
  EXPECT_LT(std::abs(refined.p_leeward / refined.exact.p_leeward - 1), 1e-3);
  EXPECT_GT(std::abs(plain.p_leeward / plain.exact.p_leeward - 1), 1e-2);
  // the samples from level 1 lie within its square around each tip, the rest from the base
  std::size_t fine = 0;
  for (int l : refined.face_level)
    fine += l == 1;
  EXPECT_GT(fine, refined.face_level.size() / 4);
  EXPECT_LT(fine, refined.face_level.size());
}

TEST(TipRefinement, APatchThatDoesNotFitIsRefusedWithItsLevel) {
  thinfsi::ghost::PlateSetup s;
  s.threads = 1, s.max_time = 0.1;
  s.refinement.levels = 1, s.refinement.size = 0.4;  // past y = 1 around the leading edge
  try {
    thinfsi::ghost::run_plate(s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("level 1"), std::string::npos) << what;
    EXPECT_NE(what.find("does not fit"), std::string::npos) << what;
  }
}
