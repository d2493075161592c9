// A solver that stores only its block of a split grid and the block's halo (Extent::block, as
// each MPI rank of fluid_service does): its arrays are the block's size, and blocks that store
// only their own cells, stepped together with an in-process exchange, give the same bits as the
// whole grid on one solver, obstacles that straddle block boundaries included.
#include <gtest/gtest.h>

#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "fluid/obstacles.hpp"
#include "fluid/solver.hpp"
#include "step_blocks.hpp"

namespace thinfsi::fluid {
namespace {

using block_tests::CopyExchange;
using block_tests::lumpy;
using block_tests::Split;

// With `obstacles`, each solver gets the walls as its stage hook (each block's own cells).
void run_split(const Boundaries& bc, const std::vector<int>& cols, const std::vector<int>& rows,
               const std::vector<Obstacle>& obstacles = {}) {
  const Grid grid{cols.back(), rows.back(), 0.0, 0.0, 1.0 / cols.back(), 1.0 / rows.back()};
  const SolverOptions options{flux_kind<RoeFlux>, 0.5, CflForm::kSum, 1};
  std::vector<std::unique_ptr<ObstacleWalls>> walls;
  auto add_walls = [&](Solver& s) {
    if (obstacles.empty()) return;
    walls.push_back(std::make_unique<ObstacleWalls>(s, SolidCells(grid, bc, obstacles)));
    walls.back()->set_solid_state(s.state());
    s.set_stage_hook(walls.back().get());
  };
  Solver whole(grid, Gas{}, bc, options);
  whole.set_initial(lumpy);
  add_walls(whole);
  const int np = int(cols.size()) - 1, n = np * (int(rows.size()) - 1);
  Split split(n);
  split.cols = cols, split.rows = rows;
  split.periodic_x = bc.left.kind == BcKind::kPeriodic;
  split.periodic_y = bc.bottom.kind == BcKind::kPeriodic;
  std::vector<std::unique_ptr<CopyExchange>> exchanges;
  std::size_t stored = 0;
  for (int b = 0; b < n; ++b) {
    const Extent e = split.block(b);
    split.solvers.push_back(std::make_unique<Solver>(grid, Gas{}, bc, options, e));
    Solver& s = *split.solvers.back();
    // the block's arrays: its cells and two halo cells on every side, nothing more
    for (int k = 0; k < 4; ++k)
      ASSERT_EQ(s.state().c[std::size_t(k)].size(),
                std::size_t(e.mx + 2 * kHalo) * std::size_t(e.my + 2 * kHalo));
    stored += s.state().c[0].size();
    s.set_initial(lumpy);
    exchanges.push_back(std::make_unique<CopyExchange>(split, b));
    s.set_block(e.j0, e.j0 + e.my, e.i0, e.i0 + e.mx, exchanges.back().get());
    add_walls(s);
  }
  // all blocks together: the grid and a halo round each block
  std::size_t halos = 0;
  for (int b = 0; b < n; ++b) {
    const Extent e = split.block(b);
    halos += 2 * std::size_t(kHalo) * std::size_t(e.mx + e.my + 2 * kHalo);
  }
  EXPECT_EQ(stored, std::size_t(grid.nx) * std::size_t(grid.ny) + halos);
  const int steps = 12;
  block_tests::step_blocks_together(split, steps);
  for (int k = 0; k < steps; ++k)
    whole.step(whole.stable_dt());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const Field4& U = split.solvers[std::size_t(split.owner(i, j))]->state();
      const Field4& W = whole.state();
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(std::memcmp(U[k] + U.ext.idx(i, j), W[k] + W.ext.idx(i, j), sizeof(double)), 0)
            << "cell (" << i << ", " << j << "), variable " << k;
    }
}

const SideBc kWall{BcKind::kWall, {}}, kOutflow{BcKind::kOutflow, {}},
    kPeriodic{BcKind::kPeriodic, {}};

TEST(BlockStorage, ThreeByTwoBlocksStoringTheirOwnCellsGiveTheWholeGridsBits) {
  const SideBc inflow{BcKind::kInflow, {1.2, 0.5, 0.1, 1.1}};
  run_split({inflow, kOutflow, kWall, kOutflow}, {0, 13, 27, 40}, {0, 15, 32});
}

TEST(BlockStorage, PeriodicSidesAcrossBlocksAndWithinOne) {
  run_split({kPeriodic, kPeriodic, kPeriodic, kPeriodic}, {0, 2, 40}, {0, 30, 32});
  run_split({kPeriodic, kPeriodic, kWall, kWall}, {0, 40}, {0, 11, 20, 32});  // x in one block
}

// A step whose top face lies one cell above a row boundary (y = 15 cells) and which a column
// boundary cuts, a block that lies wholly in it, and a polygon across a periodic side.
TEST(BlockStorage, ObstaclesAcrossBlockBoundariesGiveTheWholeGridsBits) {
  const SideBc inflow{BcKind::kInflow, {1.2, 0.5, 0.1, 1.1}};
  const std::vector<Obstacle> step{Obstacle::rectangle("step", 0.3, -0.1, 1.1, 16.0 / 32)};
  run_split({inflow, kOutflow, kWall, kOutflow}, {0, 13, 27, 40}, {0, 15, 32}, step);
  run_split({inflow, kOutflow, kWall, kOutflow}, {0, 13, 27, 40}, {0, 17, 32}, step);
  const std::vector<Obstacle> wedge{{"wedge", {{-0.1, 0.2}, {0.2, 0.5}, {-0.1, 0.8}}},
                                    Obstacle::rectangle("post", 0.5, 0.3, 0.7, 0.45)};
  run_split({kPeriodic, kPeriodic, kWall, kWall}, {0, 20, 40}, {0, 11, 20, 32}, wedge);
}

TEST(BlockStorage, AStoredBlockIsTheOnlyBlockTheSolverTakes) {
  const Grid grid{8, 8, 0.0, 0.0, 0.125, 0.125};
  Solver s(grid, Gas{}, {}, {}, Extent::block(8, 8, kHalo, 0, 4, 2, 8));
  EXPECT_EQ(s.row_begin(), 2);  // the stored block from the start
  EXPECT_EQ(s.col_end(), 4);
  EXPECT_THROW(s.set_block(0, 8, 0, 4, nullptr), std::invalid_argument);
  EXPECT_THROW(s.set_block(2, 8, 0, 8, nullptr), std::invalid_argument);
  EXPECT_NO_THROW(s.set_block(2, 8, 0, 4, nullptr));
  // a block outside the grid, or of another grid
  EXPECT_THROW(Solver(grid, Gas{}, {}, {}, Extent::block(8, 8, kHalo, 4, 9, 0, 8)),
               std::invalid_argument);
  EXPECT_THROW(Solver(grid, Gas{}, {}, {}, Extent::block(9, 8, kHalo, 0, 4, 0, 8)),
               std::invalid_argument);
}

TEST(BlockStorage, TheWholeGridsExtentIndexesAsBefore) {
  const Extent e(40, 32);
  EXPECT_TRUE(e.whole());
  EXPECT_EQ(e.size(), std::size_t(44) * std::size_t(36));
  EXPECT_EQ(e.idx(-2, -2), 0u);
  EXPECT_EQ(e.idx(0, 0), std::size_t(2 * 44 + 2));
  const Extent b = Extent::block(40, 32, kHalo, 13, 27, 15, 32);
  EXPECT_FALSE(b.whole());
  EXPECT_EQ(b.idx(11, 13), 0u);  // the block's first halo cell
  EXPECT_EQ(b.idx(28, 33), b.size() - 1);
  EXPECT_TRUE(b.stores(11, 13) && b.stores(28, 33));
  EXPECT_FALSE(b.stores(10, 20) || b.stores(20, 34) || b.stores(29, 20) || b.stores(20, 12));
}

TEST(BlockStorage, ARowIsReachedFromItsFirstStoredCell) {
  // A block that starts at column 13: a pointer to its cell (0, j) would lie before the array.
  Field4 f(Extent::block(40, 32, kHalo, 13, 27, 15, 32));
  const Extent& b = f.ext;
  for (int j = 13; j < 34; ++j)
    for (int k = 0; k < 4; ++k) {
      const GlobalRow<double> row = f.row(k, j);
      EXPECT_EQ(row.i_first, 11);
      EXPECT_EQ(row.first, f[k] + b.idx(11, j));  // inside the array, the row's first cell
      for (int i = 11; i < 29; ++i)
        EXPECT_EQ(&row[i], f[k] + b.idx(i, j)) << "cell (" << i << ", " << j << ")";
      EXPECT_EQ(row.at(29), f[k] + b.idx(28, j) + 1);  // one past the row: an end for copies
    }
  const Field4& c = f;
  EXPECT_EQ(&c.row(3, 20)[15], c[3] + b.idx(15, 20));
}

}  // namespace
}  // namespace thinfsi::fluid
