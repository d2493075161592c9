// The hook's residual next to the rod (shared slopes and face fluxes) against a cell-by-cell
// recomputation with Solver::stencil_flux, on a non-uniform flow around a tilted plate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"

TEST(Residual, MatchesCellByCellStencilFluxes) {
  thinfsi::fluid::Grid g;
  g.nx = g.ny = 48, g.dx = g.dy = 1.0 / 48;
  thinfsi::fluid::Boundaries bc;  // outflow everywhere
  thinfsi::fluid::SolverOptions opt;
  opt.threads = 1;
  thinfsi::fluid::Solver solver(g, thinfsi::fluid::Gas{}, bc, opt);
  thinfsi::ghost::Rod rod;
  rod.points = {{0.25, 0.62}, {0.55, 0.5}, {0.8, 0.3}};
  rod.velocity = {{0.0, 0.1}, {0.05, 0.0}, {0.0, -0.1}};
  rod.thickness = 0.7 * g.dx;
  thinfsi::ghost::GhostFluid gf(solver, rod);
  thinfsi::fluid::Field4 W(solver.state().ext), R(solver.state().ext);
  const thinfsi::fluid::Extent& e = W.ext;
  for (int j = -e.ng; j < e.ny + e.ng; ++j)
    for (int i = -e.ng; i < e.nx + e.ng; ++i) {
      const double x = g.xc(i), y = g.yc(j);
      W.set_prim(i, j,
                 {1 + 0.3 * std::sin(7 * x + 3 * y), 0.8 + 0.2 * std::cos(5 * y),
                  0.1 * std::sin(9 * x), 1 + 0.4 * std::cos(4 * x - 6 * y)});
    }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& a : R.c)
    a.assign(a.size(), nan);
  gf.before_fluxes(g, W);
  gf.correct_residual(g, W, R);
  const int off[8][2] = {{-2, 0}, {-1, 0}, {1, 0}, {2, 0}, {0, -2}, {0, -1}, {0, 1}, {0, 2}};
  int corrected = 0;
  for (const thinfsi::ghost::BandCell& c : gf.band().cells()) {
    if (c.i < 0 || c.j < 0 || c.i >= g.nx || c.j >= g.ny || c.covered()) continue;  // NOLINT
    thinfsi::fluid::Primitive v[8];
    bool any = false;
    for (int k = 0; k < 8; ++k) {
      const int i = c.i + off[k][0], j = c.j + off[k][1];
      const int m = gf.band().find(i, j);
      const bool sub = m >= 0 && (gf.band().cells()[std::size_t(m)].covered() ||
                                  !gf.band().same_side(c.i, c.j, i, j));
      v[k] = sub ? gf.ghost(std::size_t(m), c.sign) : W.prim(i, j);
      any = any || sub;
    }
    if (!any) {
      EXPECT_TRUE(std::isnan(R.cons(c.i, c.j).rho)) << "cell " << c.i << ' ' << c.j;
      continue;
    }
    ++corrected;
    using thinfsi::fluid::swap_uv;
    const thinfsi::fluid::Primitive w = W.prim(c.i, c.j);
    const thinfsi::fluid::Conserved fm = solver.stencil_flux(v[0], v[1], w, v[2]);
    const thinfsi::fluid::Conserved fp = solver.stencil_flux(v[1], w, v[2], v[3]);
    const thinfsi::fluid::Conserved gm =
        swap_uv(solver.stencil_flux(swap_uv(v[4]), swap_uv(v[5]), swap_uv(w), swap_uv(v[6])));
    const thinfsi::fluid::Conserved gp =
        swap_uv(solver.stencil_flux(swap_uv(v[5]), swap_uv(w), swap_uv(v[6]), swap_uv(v[7])));
    const thinfsi::fluid::Conserved ref = (1 / g.dx) * (fm - fp) + (1 / g.dy) * (gm - gp);
    const thinfsi::fluid::Conserved got = R.cons(c.i, c.j);
    EXPECT_NEAR(got.rho, ref.rho, 1e-10 * (1 + std::abs(ref.rho))) << c.i << ' ' << c.j;
    EXPECT_NEAR(got.mu, ref.mu, 1e-10 * (1 + std::abs(ref.mu)));
    EXPECT_NEAR(got.mv, ref.mv, 1e-10 * (1 + std::abs(ref.mv)));
    EXPECT_NEAR(got.E, ref.E, 1e-10 * (1 + std::abs(ref.E)));
  }
  EXPECT_EQ(std::size_t(corrected), gf.corrected_cells());
  EXPECT_GT(corrected, 50);
  for (std::size_t n = 0; n < gf.covered_cells(); ++n)
    SUCCEED();
}
