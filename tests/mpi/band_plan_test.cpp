// The band exchange's plan (fluid_service/parallel/band_plan.hpp), made for every rank of a process
// grid from the windows the ghost fluid builds: what a rank sends to another is what that one
// takes from it, cell for cell and in the same order (the counts travel in no message), and every
// band cell of a window that another rank owns is taken, once, from its owner.
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <memory>
#include <vector>

#include "band_plan.hpp"
#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "mpi_team.hpp"

namespace thinfsi::fluid_parallel {
namespace {

using thinfsi::ghost::Band;
using thinfsi::ghost::CellBox;

struct Rank {
  Band band;
  BandPlan plan;
};

// Every rank's band and plan for `rod` on the 160 x 120 grid split P x Q.
std::vector<Rank> plans(int p, int q, const thinfsi::ghost::Rod& rod, BlockLayout& layout) {
  thinfsi::fluid::Grid grid;
  grid.nx = 160, grid.ny = 120, grid.dx = grid.dy = 1.0 / 48;
  thinfsi::fluid::SolverOptions options;
  options.threads = 1;
  const std::vector<int> cols = row_starts(grid.nx, p, thinfsi::fluid::kHalo, "x");
  const std::vector<int> rows = row_starts(grid.ny, q, thinfsi::fluid::kHalo, "y");
  layout = BlockLayout(cols, rows);
  std::vector<Rank> ranks(std::size_t(p) * std::size_t(q));
  std::vector<CellBox> windows(ranks.size());
  for (int r = 0; r < p * q; ++r) {
    thinfsi::fluid::Solver solver(grid, thinfsi::fluid::Gas{}, thinfsi::fluid::Boundaries{},
                                  options);
    solver.set_block(rows[std::size_t(r / p)], rows[std::size_t(r / p) + 1],
                     cols[std::size_t(r % p)], cols[std::size_t(r % p) + 1], nullptr);
    solver.set_initial([](double, double) { return thinfsi::fluid::Primitive{1, 0, 0, 1}; });
    const thinfsi::ghost::GhostFluid ghost(solver, rod);
    ranks[std::size_t(r)].band = ghost.band();
    windows[std::size_t(r)] = ghost.band().window();
  }
  for (int r = 0; r < p * q; ++r)
    ranks[std::size_t(r)].plan =
        make_band_plan(ranks[std::size_t(r)].band, r, layout, thinfsi::fluid::kHalo, windows);
  return ranks;
}

// The cells of `band` listed by band index, as (i, j).
std::vector<std::array<int, 2>> cells_of(const Band& band, const std::vector<int>& list) {
  std::vector<std::array<int, 2>> out;
  for (int b : list)
    out.push_back({band.cells()[std::size_t(b)].i, band.cells()[std::size_t(b)].j});
  return out;
}

void check(int p, int q, const thinfsi::ghost::Rod& rod) {
  BlockLayout layout({0, 1}, {0, 1});
  const std::vector<Rank> ranks = plans(p, q, rod, layout);
  std::size_t exchanged = 0;
  for (int r = 0; r < p * q; ++r) {
    const Rank& me = ranks[std::size_t(r)];
    // every cell the rank does not own: taken once, from its owner
    std::map<int, int> taken;
    for (std::size_t k = 0; k < me.plan.peers.size(); ++k)
      for (int b : me.plan.recvs[k]) {
        ++taken[b];
        const thinfsi::ghost::BandCell& c = me.band.cells()[std::size_t(b)];
        EXPECT_EQ(layout.owner(c.i, c.j), me.plan.peers[k]) << p << "x" << q << " rank " << r;
      }
    for (std::size_t b = 0; b < me.band.size(); ++b) {
      const thinfsi::ghost::BandCell& c = me.band.cells()[b];
      const bool own = layout.owner(c.i, c.j) == r;
      EXPECT_EQ(taken.count(int(b)) ? taken[int(b)] : 0, own ? 0 : 1)
          << p << "x" << q << " rank " << r << ": cell " << c.i << ' ' << c.j;
    }
    // what it takes from each peer is what that peer sends it, in the same order
    for (std::size_t k = 0; k < me.plan.peers.size(); ++k) {
      const int o = me.plan.peers[k];
      const Rank& them = ranks[std::size_t(o)];
      std::vector<std::array<int, 2>> sent;
      for (std::size_t m = 0; m < them.plan.peers.size(); ++m)
        if (them.plan.peers[m] == r) sent = cells_of(them.band, them.plan.sends[m]);
      EXPECT_EQ(cells_of(me.band, me.plan.recvs[k]), sent)
          << p << "x" << q << ": rank " << r << " from rank " << o;
      exchanged += sent.size();
    }
  }
  EXPECT_GT(exchanged, 0u) << p << "x" << q << ": no rank exchanged a cell; the test shows nothing";
}

TEST(BandPlan, WhatOneRankSendsIsWhatTheOtherTakesInTheSameOrder) {
  thinfsi::ghost::Rod rod;
  rod.points = {{0.5, 1.9}, {1.6, 1.2}, {2.9, 0.6}};  // bent, across blocks
  rod.thickness = 0.7 / 48;
  for (const auto& [p, q] :
       {std::array{2, 2}, std::array{4, 3}, std::array{1, 4}, std::array{4, 1}})
    check(p, q, rod);
}

TEST(BandPlan, TheDomainHaloBelongsToTheBlockBesideIt) {
  const BlockLayout layout({0, 10, 20}, {0, 5, 12});
  EXPECT_EQ(layout.owner(-2, -1), 0);
  EXPECT_EQ(layout.owner(21, -2), 1);
  EXPECT_EQ(layout.owner(-1, 13), 2);
  EXPECT_EQ(layout.owner(20, 12), 3);
  EXPECT_EQ(layout.owner(10, 5), 3);
  EXPECT_TRUE((layout.owned(0, 2) == CellBox{-2, 10, -2, 5}));
  EXPECT_TRUE((layout.owned(3, 2) == CellBox{10, 22, 5, 14}));
}

}  // namespace
}  // namespace thinfsi::fluid_parallel
