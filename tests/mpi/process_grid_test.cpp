// The default process grid weighed by the rod (fluid_service/parallel/process_grid.hpp): a split
// of the ranks with more blocks along the rod than across it, never a block thinner than asked.
#include <gtest/gtest.h>

#include "process_grid.hpp"

namespace thinfsi::fluid_parallel {
namespace {

// The paper's domain at 10^8 cells (docs/performance.md, "A model of the cost per step per
// rank"): 7354 x 13576 cells, the 1 m rod 1414 cells long and 4.2 cells thick.
constexpr int kNx = 7354, kNy = 13576;
const RodCells kVertical{6.2, 1414, 1414, 4.2, 0.0};
const RodCells kHorizontal{1414, 6.2, 1414, 4.2, 0.0};

TEST(ProcessGrid, AVerticalRodGetsMoreBlocksAlongItThanAcross) {
  for (int ranks : {64, 1024}) {
    const auto g = weighed_process_grid(ranks, kNx, kNy, kVertical, 4);
    ASSERT_TRUE(g.has_value()) << ranks;
    const auto [p, q] = *g;
    EXPECT_EQ(p * q, ranks);
    EXPECT_GT(q, p) << ranks << " ranks: " << p << "x" << q;
  }
}

TEST(ProcessGrid, AHorizontalRodGetsMoreBlocksAlongX) {
  const auto g = weighed_process_grid(64, kNx, kNy, kHorizontal, 4);
  ASSERT_TRUE(g.has_value());
  EXPECT_GT((*g)[0], (*g)[1]) << (*g)[0] << "x" << (*g)[1];
}

TEST(ProcessGrid, TheChoiceIsTheModelsShortestStepAndBeatsSquareBlocksForAVerticalRod) {
  const int ranks = 1024;
  const auto g = weighed_process_grid(ranks, kNx, kNy, kVertical, 4);
  ASSERT_TRUE(g.has_value());
  const double chosen = model_step_seconds((*g)[0], (*g)[1], kNx, kNy, kVertical);
  for (int p = 1; p <= ranks; ++p) {
    if (ranks % p == 0) {
      EXPECT_LE(chosen, model_step_seconds(p, ranks / p, kNx, kNy, kVertical));
    }
  }
  EXPECT_LT(chosen, model_step_seconds(32, 32, kNx, kNy, kVertical));  // MPI_Dims_create's split
}

TEST(ProcessGrid, NoSplitWhenEveryBlockWouldBeTooThin) {
  EXPECT_FALSE(weighed_process_grid(64, 10, 10, kVertical, 4).has_value());
  const auto g = weighed_process_grid(4, 10, 40, kVertical, 4);  // only 1 x 4 has 4 cells a side
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ((*g)[0], 1);
  EXPECT_EQ((*g)[1], 4);
}

}  // namespace
}  // namespace thinfsi::fluid_parallel
