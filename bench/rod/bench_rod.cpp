// One Newmark step of the paper's flexible rod (50 elements, E = 6e9 Pa, A = 1e-3 m^2,
// I = 2.25e-9 m^4, x restrained at both tips, beta = 0.5, gamma = 1, dt = 8 us) under a 4 atm
// pressure difference, as in the coupled run: the pressures are set at every step, then advance().
// The state evolves over the run; every 2000 steps (16 ms of motion) it is restored to the one
// 2 ms after release, so the timing stays that of a rod in large, fast motion.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench_main.hpp"
#include "rod/banded.hpp"
#include "rod/rod.hpp"

namespace {

thinfsi::rod::Rod paper_rod() {
  thinfsi::rod::RodParams p;
  p.material = {6.0e9, 1000.0};
  p.section = {1.0e-3, 2.25e-9, 3.0e-3};
  p.nodes = thinfsi::rod::straight_nodes({0, -0.5}, {0, 0.5}, 50);
  p.supports = {{0, true, false, false}, {50, true, false, false}};
  p.newmark = {0.5, 1.0, 1e-10, 25};
  return thinfsi::rod::Rod(p);
}

void BM_NewmarkStepPaperRod(benchmark::State& state) {
  thinfsi::rod::Rod rod = paper_rod();
  const int nq = rod.num_quadrature_points();
  std::vector<double> pp(nq, 5 * 101325.0), pm(nq, 101325.0);
  rod.set_face_pressures(pp, pm);
  for (int n = 0; n < 250; ++n)
    rod.advance(8e-6);
  const std::vector<double> start = rod.save_state();
  long steps = 0, iterations = 0;
  for (auto _ : state) {
    if (steps % 2000 == 1999) rod.restore_state(start);
    rod.set_face_pressures(pp, pm);
    iterations += rod.advance(8e-6).iterations;
    ++steps;
  }
  state.counters["newton_iterations_per_step"] = double(iterations) / double(steps);
}
BENCHMARK(BM_NewmarkStepPaperRod)->Unit(benchmark::kMicrosecond);

void BM_ElementForceTangent(benchmark::State& state) {
  const thinfsi::rod::ElementRef r{6e6, 13.5, 0.02, 0.0, 1.0};
  thinfsi::rod::Vec6 q, f;
  thinfsi::rod::Mat6 K;
  q << 0.0, 0.0, 0.3, 0.005, 0.0195, 0.25;
  for (auto _ : state) {
    thinfsi::rod::element_force_tangent(r, q, f, K);
    benchmark::DoNotOptimize(K.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ElementForceTangent)->Unit(benchmark::kNanosecond);

// Factor and solve of a 153-dof banded (kl = ku = 5) symmetric positive definite matrix, the size
// of the paper's rod; the time includes copying the assembled matrix in (about 0.2 us).
void BM_BandedFactorSolve153(benchmark::State& state) {
  const int n = 153;
  thinfsi::rod::BandedMatrix A0(n, 5, 5);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 5); j <= std::min(n - 1, i + 5); ++j)
      A0(i, j) = i == j ? 20.0 : 1.0 / (1 + std::abs(i - j));
  thinfsi::rod::BandedMatrix A = A0;
  std::vector<double> b(n, 1.0);
  for (auto _ : state) {
    A = A0;
    A.factor();
    A.solve(b);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_BandedFactorSolve153)->Unit(benchmark::kMicrosecond);

// The same matrix through the 3x3 block-tridiagonal LDL^T that the rod uses for SPD systems.
void BM_BlockTridiagonalFactorSolve153(benchmark::State& state) {
  const int n = 153;
  thinfsi::rod::BandedMatrix A(n, 5, 5);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 5); j <= std::min(n - 1, i + 5); ++j)
      if (i / 3 - j / 3 <= 1 && j / 3 - i / 3 <= 1)
        A(i, j) = i == j ? 20.0 : 1.0 / (1 + std::abs(i - j));
  thinfsi::rod::BlockTridiagonal3 T;
  std::vector<double> b(n, 1.0);
  for (auto _ : state) {
    T.factor(A);
    T.solve(b);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_BlockTridiagonalFactorSolve153)->Unit(benchmark::kMicrosecond);

}  // namespace

THINFSI_BENCHMARK_MAIN("bench_rod")
