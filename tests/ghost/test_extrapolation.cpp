// Extrapolation across the rod (eq. 22) and velocity reconstruction (eq. 23).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>

#include "fluid/boundary.hpp"
#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"

namespace {

struct Case {
  std::unique_ptr<thinfsi::fluid::Solver> solver;
  thinfsi::ghost::Rod rod;
};

Case make(int n, thinfsi::ghost::Rod rod) {
  thinfsi::fluid::Grid g;
  g.nx = g.ny = n, g.dx = g.dy = 1.0 / n;
  thinfsi::fluid::Boundaries bc;
  bc.left.kind = bc.right.kind = bc.bottom.kind = bc.top.kind = thinfsi::fluid::BcKind::kPeriodic;
  thinfsi::fluid::SolverOptions opt;
  opt.threads = 1;
  Case s{std::make_unique<thinfsi::fluid::Solver>(g, thinfsi::fluid::Gas{}, bc, opt), rod};
  s.solver->set_initial([](double, double) { return thinfsi::fluid::Primitive{1, 0, 0, 1}; });
  return s;
}

// A straight rod through (0.5, 0.5) at 30 degrees that spans the whole domain (no tips in it).
thinfsi::ghost::Rod spanning_rod() {
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  thinfsi::ghost::Rod r;
  r.points = {{0.5 - 1.2 * c, 0.5 - 1.2 * s}, {0.5 + 1.2 * c, 0.5 + 1.2 * s}};
  r.thickness = 0.02;
  return r;
}

}  // namespace

// A field that is linear along the rod and constant along its normal is reproduced exactly by
// the upwind extrapolation, on either side, whatever the other side holds (NaN here).
TEST(Extrapolation, ReproducesAFieldConstantAlongTheNormal) {
  Case s = make(64, spanning_rod());
  thinfsi::ghost::GhostFluid gf(*s.solver, s.rod);
  const thinfsi::ghost::Vec2 t = s.rod.tangent(0), o{0.5, 0.5};
  const thinfsi::fluid::Grid& g = s.solver->grid();
  int checked = 0;
  auto field = [&](int i, int j) {
    const double xi = thinfsi::ghost::dot(thinfsi::ghost::Vec2{g.xc(i), g.yc(j)} - o, t);
    const double speed = 0.1 + 0.2 * xi;  // tangential: eq. (23) leaves it unchanged
    return thinfsi::fluid::Primitive{1 + 0.3 * xi, speed * t.x, speed * t.y, 2 + 0.5 * xi};
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int side : {1, -1}) {
    std::vector<thinfsi::fluid::Primitive> real(gf.band().size());
    for (std::size_t b = 0; b < real.size(); ++b) {
      const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
      real[b] = (c.sign == side && !c.covered()) ? field(c.i, c.j)
                                                 : thinfsi::fluid::Primitive{nan, nan, nan, nan};
    }
    gf.extrapolate_from(real);
    for (std::size_t b = 0; b < real.size(); ++b) {
      const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
      // near the edge of the halo the band is cut off and the upwind chain falls back to
      // one-sided values (docs/ghost.md); check the cells whose chain stays in the band
      if (c.i < 10 || c.j < 10 || c.i >= g.nx - 10 || c.j >= g.ny - 10) continue;
      const thinfsi::fluid::Primitive e = field(c.i, c.j), q = gf.ghost(b, side);
      ASSERT_NEAR(q.rho, e.rho, 1e-12) << c.i << ' ' << c.j << " side " << side;
      ASSERT_NEAR(q.p, e.p, 1e-12);
      ASSERT_NEAR(q.u, e.u, 1e-12);
      ASSERT_NEAR(q.v, e.v, 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

// Eq. (23): the normal velocity relative to the rod is reflected, the tangential one kept.
TEST(Extrapolation, VelocityReconstructionIdentities) {
  thinfsi::ghost::Rod rod = spanning_rod();
  const thinfsi::ghost::Vec2 vs{0.1, 0.2};
  rod.velocity = {vs, vs};
  Case s = make(40, rod);
  thinfsi::ghost::GhostFluid gf(*s.solver, rod);
  const thinfsi::ghost::Vec2 vf{0.3, -0.7};
  std::vector<thinfsi::fluid::Primitive> real(gf.band().size(),
                                              thinfsi::fluid::Primitive{1.2, vf.x, vf.y, 0.9});
  gf.extrapolate_from(real);
  const thinfsi::ghost::Vec2 n = rod.normal(0), t = rod.tangent(0);
  int ghosts = 0;
  for (std::size_t b = 0; b < gf.band().size(); ++b) {
    const thinfsi::ghost::BandCell& c = gf.band().cells()[b];
    for (int side : {1, -1}) {
      const thinfsi::fluid::Primitive q = gf.ghost(b, side);
      const thinfsi::ghost::Vec2 vg{q.u, q.v};
      if (c.sign == side && !c.covered()) {
        EXPECT_EQ(q.u, vf.x);  // a real cell of that side: its own value
        continue;
      }
      ++ghosts;
      // (the level-set normal of eq. 24 equals n to round-off of the closest-point distance)
      EXPECT_NEAR(thinfsi::ghost::dot(vg, n),
                  2 * thinfsi::ghost::dot(vs, n) - thinfsi::ghost::dot(vf, n), 1e-11);
      EXPECT_NEAR(thinfsi::ghost::dot(vg, t), thinfsi::ghost::dot(vf, t), 1e-11);
      EXPECT_NEAR(thinfsi::ghost::norm(vg - vs), thinfsi::ghost::norm(vf - vs), 1e-12);
      EXPECT_DOUBLE_EQ(q.rho, 1.2);
      EXPECT_DOUBLE_EQ(q.p, 0.9);
    }
  }
  EXPECT_GT(ghosts, 100);
}

// Two reconstructions give back the extrapolated velocity (a reflection is an involution), and a
// flow moving with the rod is not changed at all.
TEST(Extrapolation, ComovingFlowIsLeftAlone) {
  thinfsi::ghost::Rod rod = spanning_rod();
  const thinfsi::ghost::Vec2 vs{0.25, -0.4};
  rod.velocity = {vs, vs};
  Case s = make(32, rod);
  thinfsi::ghost::GhostFluid gf(*s.solver, rod);
  std::vector<thinfsi::fluid::Primitive> real(gf.band().size(),
                                              thinfsi::fluid::Primitive{1, vs.x, vs.y, 1});
  gf.extrapolate_from(real);
  for (std::size_t b = 0; b < gf.band().size(); ++b)
    for (int side : {1, -1}) {
      EXPECT_NEAR(gf.ghost(b, side).u, vs.x, 1e-14);
      EXPECT_NEAR(gf.ghost(b, side).v, vs.y, 1e-14);
    }
}

TEST(Extrapolation, PressureSamplesSeeOnlyTheirOwnSide) {
  Case s = make(40, spanning_rod());
  thinfsi::ghost::GhostFluid gf(*s.solver, s.rod);
  std::vector<thinfsi::fluid::Primitive> real(gf.band().size());
  for (std::size_t b = 0; b < real.size(); ++b)
    real[b] = gf.band().cells()[b].sign > 0 ? thinfsi::fluid::Primitive{1, 0, 0, 3.0}
                                            : thinfsi::fluid::Primitive{1, 0, 0, 0.5};
  gf.extrapolate_from(real);
  const thinfsi::ghost::Vec2 n = s.rod.normal(0);
  for (double a : {0.3, 0.5, 0.61}) {
    const thinfsi::ghost::FacePressures fp = gf.face_pressures(s.rod.point_at(0, a), n);
    EXPECT_DOUBLE_EQ(fp.p_plus, 3.0);
    EXPECT_DOUBLE_EQ(fp.p_minus, 0.5);
  }
}

// A step's first stage gathers the stage_primitive() of the U that refresh() extrapolated from,
// on the same band: its ghost values stand, and no extrapolation is done; the second stage's
// flow differs and is extrapolated. The ghost values the first stage uses are those an
// extrapolation from its W gives, bit for bit (checked against a second ghost fluid made to
// extrapolate from that W).
TEST(Extrapolation, TheFirstStageOfAStepAfterARefreshReusesItsGhostValues) {
  thinfsi::ghost::Rod rod = spanning_rod();
  rod.velocity = {{0.1, -0.2}, {0.1, -0.2}};
  Case s = make(40, rod);
  s.solver->set_initial([](double x, double y) {
    return thinfsi::fluid::Primitive{1 + 0.2 * std::sin(6 * x), 0.3 * std::cos(5 * y),
                                     0.1 * std::sin(7 * y), 1 + 0.3 * std::cos(4 * x + 3 * y)};
  });
  thinfsi::ghost::GhostFluid gf(*s.solver, rod);
  s.solver->set_stage_hook(&gf);
  // the halo as the boundaries make it, as the fluid service has it before it refreshes
  thinfsi::fluid::fill_halo(s.solver->boundaries(), s.solver->gas(), s.solver->state());
  gf.refresh(s.solver->state());
  EXPECT_EQ(gf.timers().solved, 1);
  // What the first stage's ghosts must be: an extrapolation from the stage's W, done apart.
  thinfsi::ghost::GhostFluid apart(*s.solver, rod);
  std::vector<thinfsi::fluid::Primitive> w(apart.band().size());
  const double g1 = s.solver->gas().gamma - 1;
  for (std::size_t b = 0; b < w.size(); ++b) {
    const thinfsi::ghost::BandCell& c = apart.band().cells()[b];
    w[b] = thinfsi::fluid::stage_primitive(s.solver->state().cons(c.i, c.j), g1);
  }
  apart.extrapolate_from(w);
  for (std::size_t b = 0; b < w.size(); ++b)
    for (int side : {1, -1}) {
      const thinfsi::fluid::Primitive a = gf.ghost(b, side), e = apart.ghost(b, side);
      EXPECT_EQ(std::memcmp(&a, &e, sizeof a), 0) << "cell " << b << " side " << side;
    }
  s.solver->step(0.2 * s.solver->stable_dt());
  EXPECT_EQ(gf.timers().stages, 2);
  EXPECT_EQ(gf.timers().solved, 2) << "the first stage extrapolated again, or the second did not";
}

// The force integrates (p_minus - p_plus) n over a plate with tips, each face seeing its side.
TEST(Extrapolation, ForceOnAPlateWithTips) {
  thinfsi::ghost::Rod rod;
  rod.points = {{0.3, 0.4}, {0.7, 0.63}};
  rod.thickness = 0.01;
  Case s = make(40, rod);
  thinfsi::ghost::GhostFluid gf(*s.solver, rod);
  std::vector<thinfsi::fluid::Primitive> real(gf.band().size());
  for (std::size_t b = 0; b < real.size(); ++b)
    real[b] = gf.band().cells()[b].sign > 0 ? thinfsi::fluid::Primitive{1, 0, 0, 3.0}
                                            : thinfsi::fluid::Primitive{1, 0, 0, 0.5};
  gf.extrapolate_from(real);
  const thinfsi::ghost::Vec2 f = gf.force(), n = rod.normal(0);
  const double len = thinfsi::ghost::norm(rod.points[1] - rod.points[0]);
  EXPECT_NEAR(f.x, (0.5 - 3.0) * len * n.x, 1e-12);
  EXPECT_NEAR(f.y, (0.5 - 3.0) * len * n.y, 1e-12);
}
