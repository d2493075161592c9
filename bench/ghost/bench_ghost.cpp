// Cost of the ghost fluid band work against a plain fluid step, on the 340 x 200 plate case
// (Mach 1.8, 18 degrees, h = 0.005, one thread). Results: docs/perf/ghost.md.
//
//   BM_StepPlain        one RK2 step without the hook
//   BM_StepGhost        one RK2 step with the hook; band_share = hook time / step time
//   BM_BandBuild        narrow band + causal order + stencil flags (once per rod position)
//   BM_Extrapolate      gather + extrapolation of both sides + eq. (23) (3 a step, one in the move)
//   BM_Regather         a gather that brings the last one's bits (a step's first stage): no sweep
//   BM_GhostFluxes      residual of the cells next to the rod (twice per step)
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include "bench_main.hpp"
#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "ghost/plate.hpp"

namespace {

struct Case {
  std::unique_ptr<thinfsi::fluid::Solver> solver;
  thinfsi::ghost::Rod rod;
  thinfsi::fluid::PlateExact exact;
};

Case make_case() {
  thinfsi::ghost::PlateSetup s;
  s.nx = 340, s.ny = 200;
  thinfsi::fluid::Grid grid;
  grid.nx = s.nx, grid.ny = s.ny, grid.dx = 1.7 / s.nx, grid.dy = 1.0 / s.ny;
  const double p_inf = 1.0 / 1.4;
  thinfsi::fluid::Boundaries bc;
  bc.left.kind = thinfsi::fluid::BcKind::kInflow, bc.left.inflow = {1.0, 1.8, 0.0, p_inf};
  thinfsi::fluid::SolverOptions opt;
  opt.threads = 1;
  Case c{std::make_unique<thinfsi::fluid::Solver>(grid, thinfsi::fluid::Gas{}, bc, opt),
         thinfsi::ghost::plate_rod(s),
         {}};
  c.exact = thinfsi::fluid::plate_exact(1.8, 18.0 * 3.141592653589793 / 180, 1.4, c.rod.points[0].x,
                                        c.rod.points[0].y, c.rod.points[1].x, c.rod.points[1].y);
  c.solver->set_initial([&](double x, double y) {
    const auto q = c.exact.state(x, y);
    return thinfsi::fluid::Primitive{q.rho, q.u, q.v, q.p};
  });
  return c;
}

thinfsi::fluid::Field4 primitives(const thinfsi::fluid::Solver& s) {
  thinfsi::fluid::Field4 W(s.state().ext);
  const thinfsi::fluid::Extent& e = W.ext;
  for (int j = -e.ng; j < e.ny + e.ng; ++j)
    for (int i = -e.ng; i < e.nx + e.ng; ++i)
      W.set_prim(
          i, j,
          thinfsi::fluid::to_primitive(
              s.state().cons(std::clamp(i, 0, e.nx - 1), std::clamp(j, 0, e.ny - 1)), s.gas()));
  return W;
}

void BM_StepPlain(benchmark::State& st) {
  Case c = make_case();
  const double dt = c.solver->stable_dt();
  for (auto _ : st)
    c.solver->step(dt);
}
BENCHMARK(BM_StepPlain)->Unit(benchmark::kMillisecond);

void BM_StepGhost(benchmark::State& st) {
  Case c = make_case();
  thinfsi::ghost::GhostFluid gf(*c.solver, c.rod);
  c.solver->set_stage_hook(&gf);
  const double dt = c.solver->stable_dt();
  gf.reset_timers();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st)
    c.solver->step(dt);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // share of the step's wall time spent in the hook (same steps, same flow)
  st.counters["band_share"] = (gf.timers().extrapolate + gf.timers().fluxes) / total;
  st.counters["band_cells"] = double(gf.band().size());
  st.counters["corrected"] = double(gf.corrected_cells());
  st.counters["faces"] = double(gf.ghost_faces());
  st.counters["slopes"] = double(gf.ghost_slopes());
}
BENCHMARK(BM_StepGhost)->Unit(benchmark::kMillisecond);

void BM_BandBuild(benchmark::State& st) {
  Case c = make_case();
  thinfsi::ghost::GhostFluid gf(*c.solver, c.rod);
  for (auto _ : st)
    gf.move_rod(c.rod, c.solver->state());
}
BENCHMARK(BM_BandBuild)->Unit(benchmark::kMicrosecond);

// Two fields that differ in one band cell's pressure by a part in 10^12, taken in turn, so that
// each gather brings new bits and is extrapolated (the same W again is not: BM_Regather).
void BM_Extrapolate(benchmark::State& st) {
  Case c = make_case();
  thinfsi::ghost::GhostFluid gf(*c.solver, c.rod);
  const thinfsi::fluid::Field4 W = primitives(*c.solver);
  thinfsi::fluid::Field4 W2 = W;
  const thinfsi::ghost::BandCell& cell = gf.band().cells()[0];
  W2[3][W2.ext.idx(cell.i, cell.j)] *= 1 + 1e-12;
  bool second = false;
  for (auto _ : st) {
    gf.before_fluxes(c.solver->grid(), second ? W2 : W);
    second = !second;
  }
}
BENCHMARK(BM_Extrapolate)->Unit(benchmark::kMicrosecond);

// A step's first stage after the refresh: the gather of the same bits, then no extrapolation.
void BM_Regather(benchmark::State& st) {
  Case c = make_case();
  thinfsi::ghost::GhostFluid gf(*c.solver, c.rod);
  const thinfsi::fluid::Field4 W = primitives(*c.solver);
  gf.before_fluxes(c.solver->grid(), W);
  for (auto _ : st)
    gf.before_fluxes(c.solver->grid(), W);
}
BENCHMARK(BM_Regather)->Unit(benchmark::kMicrosecond);

void BM_GhostFluxes(benchmark::State& st) {
  Case c = make_case();
  thinfsi::ghost::GhostFluid gf(*c.solver, c.rod);
  const thinfsi::fluid::Field4 W = primitives(*c.solver);
  thinfsi::fluid::Field4 R(W.ext);
  gf.before_fluxes(c.solver->grid(), W);
  for (auto _ : st)
    gf.correct_residual(c.solver->grid(), W, R);
}
BENCHMARK(BM_GhostFluxes)->Unit(benchmark::kMicrosecond);

}  // namespace

THINFSI_BENCHMARK_MAIN("bench_ghost")
