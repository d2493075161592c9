// bench_row_sums_join: what rank 0 computes for the row sums' gather (MpiTeam::row_sums) on N
// ranks of a process grid P x Q over NY rows: its log2 N joins up the binomial tree
// (fluid_parallel::join_packed: unpack both runs, join their RowTrees, pack), the other ranks'
// runs made beforehand. Its bytes per message are counters: what the model (cost_model.py)
// charges beta for. No MPI: the joins alone, on one core (docs/performance.md, "Scaling").
//
//   build/bin/bench_row_sums_join [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "bench_main.hpp"
#include "gathered_sums.hpp"

namespace {

using thinfsi::fluid_parallel::GatheredSums;

// Rank k's packed part: rows of its block row when it is the rightmost block of it.
std::vector<double> part_of(int k, int p, int q, int ny) {
  GatheredSums g;
  g.least = 1e-3 + 1e-9 * k;
  const int row_block = k / p;
  if (k % p == p - 1) {
    const int j0 = int(std::int64_t(ny) * row_block / q),
              j1 = int(std::int64_t(ny) * (row_block + 1) / q);
    double v[GatheredSums::kPerRow];
    for (int j = j0; j < j1; ++j) {
      for (int c = 0; c < GatheredSums::kPerRow; ++c)
        v[c] = 1.0 + 1e-7 * j + c;
      g.rows.add_row(j, v);
    }
  }
  return g.packed();
}

// Rank r's run of ranks [r, r + width), joined as tree_combine joins it.
std::vector<double> run_of(int r, int width, int n, int p, int q, int ny) {
  std::vector<double> run = part_of(r, p, q, ny);
  for (int step = 1; step < width && r + step < n; step *= 2)
    thinfsi::fluid_parallel::join_packed(run, run_of(r + step, step, n, p, q, ny));
  return run;
}

void BM_RankZeroJoins(benchmark::State& state) {
  const int p = int(state.range(0)), q = int(state.range(1)), ny = int(state.range(2));
  const int n = p * q;
  std::vector<std::vector<double>> next;  // what rank 0 takes at each round
  for (int step = 1; step < n; step *= 2)
    next.push_back(run_of(step, step, n, p, q, ny));
  double bytes = 0, largest = 0;
  for (const auto& m : next)
    bytes += 8.0 * double(m.size()), largest = std::max(largest, 8.0 * double(m.size()));
  for (auto _ : state) {
    std::vector<double> run = part_of(0, p, q, ny);
    for (const auto& m : next)
      thinfsi::fluid_parallel::join_packed(run, m);
    benchmark::DoNotOptimize(run.data());
  }
  state.counters["rounds"] = double(next.size());
  state.counters["join_s"] =
      benchmark::Counter(double(next.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
  state.counters["bytes_in"] = bytes;  // into rank 0, all rounds
  state.counters["largest_msg"] = largest;
  state.counters["bytes_before"] = 80.0 * ny + 16.0 * n;  // the row-order gather's, at rank 0
}

// The model's grid (cost_model.py: 7354 x 13576, 10^8 cells) on its weighed process grids at 64,
// 1024 and 16384 ranks, and 1 x 1024.
BENCHMARK(BM_RankZeroJoins)
    ->Args({2, 32, 13576})
    ->Args({2, 512, 13576})
    ->Args({1, 1024, 13576})
    ->Args({16, 1024, 13576})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

THINFSI_BENCHMARK_MAIN("bench_row_sums_join")
