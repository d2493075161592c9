// A grid shared out in P x Q blocks of rows and columns (Solver::set_block, as the MPI ranks of
// fluid_service do), one thread per block and an in-process exchange: every block's cells and
// every sum, handed from block to block along the rows (Solver::continue_row_sums), are the
// same bits as the whole grid's on one solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "fluid/row_tree.hpp"
#include "fluid/solver.hpp"
#include "step_blocks.hpp"

namespace thinfsi::fluid {
namespace {

using block_tests::CopyExchange;
using block_tests::expect_same_bits;
using block_tests::lumpy;
using block_tests::Split;

void run_blocks(const Boundaries& bc, const std::vector<int>& cols, const std::vector<int>& rows) {
  const Grid grid{cols.back(), rows.back(), 0.0, 0.0, 1.0 / cols.back(), 1.0 / rows.back()};
  const SolverOptions options{flux_kind<RoeFlux>, 0.5, CflForm::kSum, 1};
  Solver whole(grid, Gas{}, bc, options);
  whole.set_initial(lumpy);
  const int np = int(cols.size()) - 1, n = np * (int(rows.size()) - 1);
  Split blocks(n);
  blocks.cols = cols, blocks.rows = rows;
  blocks.periodic_x = bc.left.kind == BcKind::kPeriodic;
  blocks.periodic_y = bc.bottom.kind == BcKind::kPeriodic;
  std::vector<std::unique_ptr<CopyExchange>> exchanges;
  for (int b = 0; b < n; ++b) {
    const std::size_t p = std::size_t(b % np), q = std::size_t(b / np);
    blocks.solvers.push_back(std::make_unique<Solver>(grid, Gas{}, bc, options));
    blocks.solvers.back()->set_initial(lumpy);
    exchanges.push_back(std::make_unique<CopyExchange>(blocks, b));
    blocks.solvers.back()->set_block(rows[q], rows[q + 1], cols[p], cols[p + 1],
                                     exchanges.back().get());
  }
  const int steps = 12;
  block_tests::step_blocks_together(blocks, steps);
  double dt = 0;
  for (int k = 0; k < steps; ++k)
    whole.step(dt = whole.stable_dt());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const Field4& U = blocks.solvers[std::size_t(blocks.owner(i, j))]->state();
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(
            std::memcmp(U[k] + U.ext.idx(i, j), whole.state()[k] + U.ext.idx(i, j), sizeof(double)),
            0)
            << "cell (" << i << ", " << j << "), variable " << k;
    }
  // the sums: along each block row from left to right, then each block row's rows in a RowTree
  // of its own, the trees joined in order (as the ranks join theirs)
  RowTree sums(10);
  for (std::size_t q = 0; q + 1 < rows.size(); ++q) {
    std::vector<double> acc(std::size_t(rows[q + 1] - rows[q]) * Solver::kRowSums, 0.0);
    const std::vector<double> right =
        blocks.solvers[std::size_t(np) * (q + 1) - 1]->right_edge_fluxes();
    for (int p = 0; p < np; ++p)
      blocks.solvers[std::size_t(np) * q + std::size_t(p)]->continue_row_sums(acc, right);
    const std::vector<double> r =
        blocks.solvers[std::size_t(np) * (q + 1) - 1]->finish_row_sums(acc);
    RowTree mine(10);
    for (int j = rows[q]; j < rows[q + 1]; ++j)
      mine.add_row(j, r.data() + 10 * std::size_t(j - rows[q]));
    sums.append(mine);
  }
  const std::vector<double> s = sums.sum();
  const Conserved total{s[0], s[1], s[2], s[3]}, out{s[6], s[7], s[8], s[9]};
  const double change = s[4], rho = s[5];
  expect_same_bits(grid.cell_volume() * total, whole.totals(), "totals");
  expect_same_bits(dt * out, whole.last_boundary_outflow(), "boundary outflow");
  const double relative = change / rho, expected = whole.last_relative_change();
  EXPECT_EQ(std::memcmp(&relative, &expected, sizeof relative), 0) << relative << " " << expected;
}

const SideBc kWall{BcKind::kWall, {}}, kOutflow{BcKind::kOutflow, {}},
    kPeriodic{BcKind::kPeriodic, {}};

TEST(Blocks2d, ThreeByTwoBlocksGiveTheWholeGridsBitsWithInflowWallAndOutflowSides) {
  const SideBc inflow{BcKind::kInflow, {1.2, 0.5, 0.1, 1.1}};
  run_blocks({inflow, kOutflow, kWall, kOutflow}, {0, 13, 27, 40}, {0, 15, 32});
}

TEST(Blocks2d, TwoByTwoBlocksGiveTheWholeGridsBitsWithPeriodicSides) {
  run_blocks({kPeriodic, kPeriodic, kPeriodic, kPeriodic}, {0, 2, 40}, {0, 30, 32});
}

TEST(Blocks2d, FourColumnsAndOneBlockGiveTheWholeGridsBits) {
  run_blocks({kWall, kOutflow, kWall, kWall}, {0, 9, 21, 33, 40}, {0, 32});
  run_blocks({kWall, kOutflow, kWall, kWall}, {0, 40}, {0, 32});  // the sums of a whole row
}

TEST(Blocks2d, ABlockOfFewerThanTwoColumnsIsRefused) {
  Solver s({8, 8, 0.0, 0.0, 0.125, 0.125}, Gas{}, {}, {});
  EXPECT_THROW(s.set_block(0, 8, 3, 4, nullptr), std::invalid_argument);
  EXPECT_THROW(s.set_block(0, 8, 0, 9, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace thinfsi::fluid
