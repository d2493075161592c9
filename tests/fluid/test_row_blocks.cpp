// A grid shared out in blocks of rows (Solver::set_rows, as the MPI ranks of fluid_service do),
// here with one thread per block and an in-process exchange: every block's rows and every sum
// are the same bits as the whole grid's on one solver.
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

void run_blocks(const Boundaries& bc, const std::vector<int>& starts) {
  const Grid grid{40, 32, 0.0, 0.0, 1.0 / 40, 1.0 / 32};
  const SolverOptions options{flux_kind<RoeFlux>, 0.5, CflForm::kSum, 1};
  Solver whole(grid, Gas{}, bc, options);
  whole.set_initial(lumpy);
  const int n = int(starts.size()) - 1;
  Split blocks(n);  // one column of blocks
  blocks.cols = {0, grid.nx}, blocks.rows = starts;
  blocks.periodic_x = bc.left.kind == BcKind::kPeriodic;
  blocks.periodic_y = bc.bottom.kind == BcKind::kPeriodic;
  std::vector<std::unique_ptr<CopyExchange>> exchanges;
  for (int b = 0; b < n; ++b) {
    blocks.solvers.push_back(std::make_unique<Solver>(grid, Gas{}, bc, options));
    blocks.solvers.back()->set_initial(lumpy);
    exchanges.push_back(std::make_unique<CopyExchange>(blocks, b));
    blocks.solvers.back()->set_rows(starts[std::size_t(b)], starts[std::size_t(b) + 1],
                                    exchanges.back().get());
  }
  const int steps = 12;
  block_tests::step_blocks_together(blocks, steps);
  double dt = 0;
  for (int k = 0; k < steps; ++k)
    whole.step(dt = whole.stable_dt());
  // the fields, row by row, from each row's block
  for (int j = 0; j < grid.ny; ++j) {
    const Field4& U = blocks.solvers[std::size_t(blocks.owner(0, j))]->state();
    for (int k = 0; k < 4; ++k)
      ASSERT_EQ(std::memcmp(U[k] + U.ext.idx(0, j), whole.state()[k] + U.ext.idx(0, j),
                            sizeof(double) * std::size_t(grid.nx)),
                0)
          << "row " << j << ", variable " << k;
  }
  // the sums: every block's rows in a RowTree of its own, the trees joined in order
  RowTree sums(10);
  for (const auto& s : blocks.solvers) {
    const std::vector<Conserved> t = s->row_totals();
    const std::vector<std::array<double, 2>> c = s->row_changes();
    const std::vector<double> o = s->row_outflow();
    RowTree mine(10);
    for (std::size_t r = 0; r < t.size(); ++r) {
      const double row[10] = {t[r].rho, t[r].mu,  t[r].mv,      t[r].E,       c[r][0],
                              c[r][1],  o[4 * r], o[4 * r + 1], o[4 * r + 2], o[4 * r + 3]};
      mine.add_row(s->row_begin() + std::int64_t(r), row);
    }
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

TEST(RowBlocks, ThreeBlocksGiveTheWholeGridsBitsWithInflowWallAndOutflowSides) {
  const SideBc inflow{BcKind::kInflow, {1.2, 0.5, 0.1, 1.1}};
  run_blocks({inflow, {BcKind::kOutflow, {}}, {BcKind::kWall, {}}, {BcKind::kOutflow, {}}},
             {0, 10, 21, 32});
}

TEST(RowBlocks, FourBlocksGiveTheWholeGridsBitsWithPeriodicRows) {
  const SideBc wall{BcKind::kWall, {}}, periodic{BcKind::kPeriodic, {}};
  run_blocks({wall, wall, periodic, periodic}, {0, 2, 16, 30, 32});
}

TEST(RowBlocks, ABlockOfFewerThanTwoRowsIsRefused) {
  Solver s({8, 8, 0.0, 0.0, 0.125, 0.125}, Gas{}, {}, {});
  EXPECT_THROW(s.set_rows(3, 4, nullptr), std::invalid_argument);
  EXPECT_THROW(s.set_rows(0, 9, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace thinfsi::fluid
