#include "process_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace thinfsi::fluid_parallel {
namespace {

// One core's costs, from one run of bench/mpi/calibrate.py (the same as bench/mpi/cost_model.py's;
// docs/performance.md, "Scaling"), and a cluster network's latency and bandwidth (an
// InfiniBand-class one).
constexpr double kCell = 22.7e-9;         // fluxes and update, a cell and a stage
constexpr double kCorrect = 66e-9;        // a corrected residual, a cell and a stage
constexpr double kExtrapolate = 15.9e-9;  // a band cell, each of 2 extrapolations a step
constexpr double kRegather = 7.5e-9;      // a band cell, a step's first stage (no extrapolation)
constexpr double kRebuild = 110e-9;       // a band cell, once a step (the rod moved; bench_ghost's
                                          // BM_BandBuild, a move_rod, with its extrapolation)
constexpr double kPlan = 8.8e-9;          // a window cell, the band exchange's plan, once a move
constexpr double kPack = 1.8e-9;          // a band cell sent or taken, each of 4 shares a step
constexpr double kJoin = 0.43e-6;         // a join of the row sums' gather, each of its rounds
constexpr double kAlpha = 2e-6, kBeta = 12.5e9;
constexpr double kBandCells = 4;  // ghost::GhostOptions::band_cells

}  // namespace

double model_step_seconds(int p, int q, int nx, int ny, const RodCells& rod) {
  const double n = double(p) * q, cols = double(nx) / p, rows = double(ny) / q;
  const double compute = 2 * kCell * nx * ny / n;
  const double halo =
      2 * (2 * (kAlpha + 64 * (rows + 4) / kBeta) + 2 * (kAlpha + 64 * (cols + 4) / kBeta));
  // the rows' sums along each row of blocks, then up a tree to rank 0 with each rank's dt_CFL,
  // each hop a RowTree of at most 2 log2 ny nodes of 96 bytes, joined on the way
  const double sums = p * (kAlpha + 96 * rows / kBeta) +
                      std::log2(n) * (kAlpha + kJoin + 2 * 96 * std::log2(double(ny)) / kBeta);
  // The step's other collectives (counted on a run, docs/performance.md): 2 calls from rank 0
  // (one broadcast of CallMessage's 8192 bytes each: ADVANCE, SET_INTERFACE with its pressure
  // query) and the pressures' gather with a word of each rank (a tree:
  // fluid_parallel::tree_gather), each hop of a tree alpha + bytes / beta. No vote after the
  // stages and no agreement after the calls: the gathers bring each rank's outcome to rank 0.
  const double other = 3 * kAlpha * std::log2(n) + 2 * 8192 * std::log2(n) / kBeta + 8 * n / kBeta;
  double ghost = 0, band = 0;
  if (rod.length > 0) {
    // the band: h_s + 2 band_cells cells across the rod; corrected cells about 0.64 of it
    const double across = rod.thickness + 2 * kBandCells;
    const double cells = across * rod.length, corrected = 0.64 * cells;
    const double crossed = std::max({1.0, rod.width / cols, rod.height / rows});
    // the window: the rod's part in a block and a margin at each end, 3 radius + 5 cells or,
    // where the upwind chains along the rod reach farther (2 radius / sin a cells for a rod at
    // an angle a to the nearest axis; none along an axis, tests/ghost/test_band_window.cpp), twice
    // that (the window grows by doubling)
    const double radius = 0.5 * rod.thickness + kBandCells;
    const double chain = rod.angle > 0 ? 2 * radius / std::sin(rod.angle) : 0.0;
    const double margin = std::min(rod.length, std::max(3 * radius + 5, 2 * chain));
    const double window = std::min(cells, across * (rod.length / crossed + 2 * margin));
    const double shared = std::min(cells, across * 2 * margin);  // from the neighbours
    ghost = 2 * kCorrect * corrected / crossed;
    // four shares a step (two stages, after the step, after the move) with the neighbours
    // (the margin's cells taken from up to 8 of them and as many sent), and once a move the
    // windows' allgather and the exchange's plan (MpiTeam::share_band); two extrapolations
    // beside the rebuild's own (the flow after the step at the old position, in the move), after
    // the move and at the second stage, and the first stage's gather of the same bits as the
    // one after the move (GhostFluid::extrapolate_gathered)
    if (n > 1)
      band = 4 * (8 * kAlpha + 32 * 2 * shared / kBeta + kPack * 2 * shared) +
             kAlpha * std::log2(n) + 16 * n / kBeta + kPlan * window;
    band += (2 * kExtrapolate + kRegather + kRebuild) * window;
  }
  return compute + halo + sums + other + ghost + band;
}

std::optional<std::array<int, 2>> weighed_process_grid(int ranks, int nx, int ny,
                                                       const RodCells& rod, int min_cells) {
  std::optional<std::array<int, 2>> best;
  double best_t = 0;
  int best_skew = 0;
  for (int p = 1; p <= ranks; ++p) {
    if (ranks % p != 0) continue;
    const int q = ranks / p;
    if (nx / p < min_cells || ny / q < min_cells || (p > 1 && ny < 2)) continue;
    const double t = model_step_seconds(p, q, nx, ny, rod);
    const int skew = std::abs(p - q);
    if (!best || t < best_t || (t == best_t && skew < best_skew))
      best = std::array<int, 2>{p, q}, best_t = t, best_skew = skew;
  }
  return best;
}

}  // namespace thinfsi::fluid_parallel
