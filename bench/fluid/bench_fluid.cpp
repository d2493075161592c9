// Fluid throughput: cell-updates per second, one update = one full RK2 step of one cell (two
// stages, each with MUSCL characteristic reconstruction and fluxes in x and y).
//
//   build/bin/bench_fluid                       # every flux, 400x400 and 800x800, 1 and 2 threads
//   build/bin/bench_fluid --benchmark_filter=roe/400
//
// The problem is the four-quadrant 2D Riemann problem (Lax-Liu configuration 3), outflow on every
// side, advanced for a few steps before timing so that every wave family is present.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <string>

#include "bench_main.hpp"
#include "fluid/solver.hpp"

namespace {

using namespace thinfsi::fluid;

Primitive quadrants(double x, double y) {
  if (x > 0.5 && y > 0.5) return {1.5, 0.0, 0.0, 1.5};
  if (x <= 0.5 && y > 0.5) return {0.5323, 1.206, 0.0, 0.3};
  if (x <= 0.5 && y <= 0.5) return {0.138, 1.206, 1.206, 0.029};
  return {0.5323, 0.0, 1.206, 0.3};
}

void run(benchmark::State& state, FluxKind flux) {
  const int n = int(state.range(0));
  const int threads = int(state.range(1));
  const Grid grid{n, n, 0.0, 0.0, 1.0 / n, 1.0 / n};
  const SideBc out{BcKind::kOutflow, {}};
  Solver s(grid, Gas{}, {out, out, out, out}, {flux, 0.5, CflForm::kSum, threads});
  s.set_initial(quadrants);
  for (int k = 0; k < 5; ++k)
    s.step(s.stable_dt());
  const double dt = s.stable_dt();
  for (auto _ : state)
    s.step(dt);
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(double(n) * n, benchmark::Counter::kIsIterationInvariantRate);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_rss_MiB"] = double(ru.ru_maxrss) / 1024.0;
}

void args(benchmark::internal::Benchmark* b) {
  for (int n : {400, 800})
    for (int t : {1, 2})
      b->Args({n, t});
  b->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
}

// One benchmark per flux of the registry, named after it (efm/n:400/threads:1, ...).
const bool kRegistered = [] {
  for (FluxKind flux : kAllFluxKinds)
    benchmark::RegisterBenchmark(std::string(flux_name(flux)).c_str(),
                                 [flux](benchmark::State& state) { run(state, flux); })
        ->Apply(args);
  return true;
}();

}  // namespace

THINFSI_BENCHMARK_MAIN("bench_fluid")
