// A flux in two halves (fluid/flux.hpp): the solver's face loops run RoeFlux::waves and
// RoeFlux::from_waves as two loops over blocks of faces, the first half kept in scratch rows. The
// residual they give must be bitwise the one that RoeFlux::operator() gives face by face
// (Solver::stencil_flux), on a grid whose rows cross the block boundaries and end in a partial
// block, with shocks, transonic rarefactions and smooth regions in it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "fluid/flux_roe.hpp"
#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

// Recomputes R cell by cell from W with stencil_flux and counts the cells whose bits differ.
class RecomputingHook : public StageHook {
 public:
  explicit RecomputingHook(const Solver& s) : solver_(s) {}
  void before_fluxes(const Grid&, const Field4&) override {}
  void correct_residual(const Grid& g, const Field4& W, Field4& R) override {
    const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const Conserved fm = solver_.stencil_flux(W.prim(i - 2, j), W.prim(i - 1, j), W.prim(i, j),
                                                  W.prim(i + 1, j));
        const Conserved fp = solver_.stencil_flux(W.prim(i - 1, j), W.prim(i, j), W.prim(i + 1, j),
                                                  W.prim(i + 2, j));
        const Conserved gm =
            swap_uv(solver_.stencil_flux(swap_uv(W.prim(i, j - 2)), swap_uv(W.prim(i, j - 1)),
                                         swap_uv(W.prim(i, j)), swap_uv(W.prim(i, j + 1))));
        const Conserved gp =
            swap_uv(solver_.stencil_flux(swap_uv(W.prim(i, j - 1)), swap_uv(W.prim(i, j)),
                                         swap_uv(W.prim(i, j + 1)), swap_uv(W.prim(i, j + 2))));
        const Conserved got = R.cons(i, j);
        const double want[4] = {(fm.rho - fp.rho) * idx + (gm.rho - gp.rho) * idy,
                                (fm.mu - fp.mu) * idx + (gm.mu - gp.mu) * idy,
                                (fm.mv - fp.mv) * idx + (gm.mv - gp.mv) * idy,
                                (fm.E - fp.E) * idx + (gm.E - gp.E) * idy};
        const double have[4] = {got.rho, got.mu, got.mv, got.E};
        ++cells;
        if (std::memcmp(want, have, sizeof want) != 0) ++differing;
      }
  }
  long cells = 0, differing = 0;

 private:
  const Solver& solver_;
};

// Three steps of Roe's sweep on an nx x ny grid of [0, 1]^2 from `initial`, each stage's R
// recomputed face by face: checks every cell was seen and none differs.
template <class Initial>
void expect_sweep_bits_of_functor(int nx, int ny, const Initial& initial) {
  Grid g;
  g.nx = nx, g.ny = ny, g.dx = 1.0 / nx, g.dy = 1.0 / ny;
  const SideBc out{BcKind::kOutflow, {}};
  SolverOptions opt;
  opt.threads = 1;
  opt.flux = flux_kind<RoeFlux>;
  Solver solver(g, Gas{}, {out, out, out, out}, opt);
  solver.set_initial(initial);
  RecomputingHook hook(solver);
  solver.set_stage_hook(&hook);
  for (int k = 0; k < 3; ++k)
    solver.step(solver.stable_dt());
  EXPECT_EQ(hook.cells, 6L * g.nx * g.ny);  // three steps of two stages
  EXPECT_EQ(hook.differing, 0);
}

TEST(FluxHalves, RoeHalvesInTheSweepGiveTheBitsOfTheFunctor) {
  static_assert(FluxInHalves<RoeFlux>);
  // 300 columns: rows of 2 blocks and a part. A Sod-like tube along x with a transonic
  // rarefaction (the left state moves right), crossed by a shear layer and a smooth bump along y.
  expect_sweep_bits_of_functor(300, 40, [](double x, double y) {
    const double bump = 0.2 * std::exp(-50 * (y - 0.5) * (y - 0.5));
    return x < 0.37 ? Primitive{1.0 + bump, 0.75, y > 0.6 ? 0.3 : -0.1, 1.0}
                    : Primitive{0.125, 0.0, 0.05 * std::sin(9 * x), 0.1};
  });
}

// The same where Roe's linearisation is not physical (Toro's test 2 along x, across a shear
// layer): there the face loops' fallback (HLLE, made again for the flagged faces of a block) must
// give the bits of the functor, which falls back face by face.
TEST(FluxHalves, RoeFallbackInTheSweepGivesTheBitsOfTheFunctor) {
  const Primitive l{1.0, -2.0, 0.0, 0.4}, r{1.0, 2.0, 0.0, 0.4};
  double holds = 1;
  RoeFlux::from_waves(l, r, RoeFlux::waves(l, r, Gas{}), Gas{}, holds);
  ASSERT_LE(holds, 0.0) << "the data must need the fallback";
  expect_sweep_bits_of_functor(300, 20, [](double x, double y) {
    const double v = y > 0.5 ? 0.2 : -0.2;
    return x < 0.61 ? Primitive{1.0, -2.0, v, 0.4} : Primitive{1.0, 2.0, v, 0.4};
  });
}

}  // namespace
}  // namespace thinfsi::fluid
