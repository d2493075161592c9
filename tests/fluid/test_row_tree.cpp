// RowTree: the sum over rows is one fixed pairwise tree whatever pieces the rows came in, checked
// against a recursive sum over aligned blocks written here, on values whose sums in another order
// have other bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluid/row_tree.hpp"

namespace thinfsi::fluid {
namespace {

constexpr int kWidth = 3;

// Row j's numbers: magnitudes over many decades and both signs, so that sums in different
// orders round differently.
std::vector<double> rows_of(int ny, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-6, 6);
  std::vector<double> v(std::size_t(ny) * kWidth);
  for (double& x : v)
    x = mantissa(gen) * std::pow(10.0, decade(gen));
  return v;
}

// The reference: block (m, k) = block (m - 1, 2k) + block (m - 1, 2k + 1), recursively; the
// blocks of the set bits of ny added from the largest (leftmost) on.
double block_sum(const std::vector<double>& v, int q, int m, long k) {
  if (m == 0) return v[std::size_t(k) * kWidth + std::size_t(q)];
  return block_sum(v, q, m - 1, 2 * k) + block_sum(v, q, m - 1, 2 * k + 1);
}

std::vector<double> reference(const std::vector<double>& v, int ny) {
  std::vector<double> s(kWidth, 0.0);
  for (int q = 0; q < kWidth; ++q) {
    bool first = true;
    long start = 0;
    for (int m = 30; m >= 0; --m) {
      if (!(ny >> m & 1)) continue;
      const double b = block_sum(v, q, m, start >> m);
      s[std::size_t(q)] = first ? b : s[std::size_t(q)] + b;
      first = false, start += 1L << m;
    }
  }
  return s;
}

RowTree tree_of(const std::vector<double>& v, int begin, int end) {
  RowTree t(kWidth);
  for (int j = begin; j < end; ++j)
    t.add_row(j, v.data() + std::size_t(j) * kWidth);
  return t;
}

void expect_bits(const std::vector<double>& got, const std::vector<double>& want,
                 const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  EXPECT_EQ(std::memcmp(got.data(), want.data(), sizeof(double) * got.size()), 0)
      << what << ": " << got[0] << " against " << want[0];
}

TEST(RowTree, TheWholeGridsRowsGiveTheRecursiveSumOverAlignedBlocks) {
  for (int ny = 1; ny <= 140; ++ny) {
    const std::vector<double> v = rows_of(ny, unsigned(ny));
    const RowTree t = tree_of(v, 0, ny);
    expect_bits(t.sum(), reference(v, ny), "ny = " + std::to_string(ny));
    EXPECT_EQ(int(t.nodes()), __builtin_popcount(unsigned(ny))) << "ny = " << ny;
  }
}

TEST(RowTree, TheDataTellOrdersApart) {  // else the tests here could not fail
  const int ny = 100;
  const std::vector<double> v = rows_of(ny, 7);
  int differ = 0;
  for (int q = 0; q < kWidth; ++q) {
    double in_order = 0;
    for (int j = 0; j < ny; ++j)
      in_order += v[std::size_t(j) * kWidth + std::size_t(q)];
    differ += in_order != reference(v, ny)[std::size_t(q)];
  }
  EXPECT_GT(differ, 0);
}

TEST(RowTree, AnySplitIntoPiecesJoinedInAnyGroupingGivesTheSameBits) {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 400; ++trial) {
    const int ny = 1 + int(gen() % 300);
    const int pieces = 1 + int(gen() % 9);
    std::vector<int> cuts{0, ny};
    for (int c = 1; c < pieces; ++c)
      cuts.push_back(int(gen() % unsigned(ny + 1)));  // (empty pieces too)
    std::sort(cuts.begin(), cuts.end());
    const std::vector<double> v = rows_of(ny, unsigned(trial));
    std::vector<RowTree> part;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      RowTree p = tree_of(v, cuts[c], cuts[c + 1]);
      // what a process sends: its nodes as numbers
      const std::vector<double> numbers = p.packed();
      part.push_back(RowTree::unpacked(kWidth, numbers.data(), numbers.size()));
    }
    // left to right, and as a binomial tree of processes joins them (each with its right pair)
    RowTree chain(kWidth);
    for (const RowTree& p : part)
      chain.append(p);
    std::vector<RowTree> level = part;
    while (level.size() > 1) {
      std::vector<RowTree> up;
      for (std::size_t k = 0; k < level.size(); k += 2) {
        up.push_back(level[k]);
        if (k + 1 < level.size()) up.back().append(level[k + 1]);
      }
      level = up;
    }
    const std::string what = "ny " + std::to_string(ny) + ", " + std::to_string(pieces) + " pieces";
    expect_bits(chain.sum(), reference(v, ny), what + ", in a chain");
    expect_bits(level[0].sum(), reference(v, ny), what + ", as a tree");
    EXPECT_LE(chain.nodes(), 9u) << what;  // one per set bit of ny: ny < 512
  }
}

TEST(RowTree, APieceHoldsFewNodes) {
  // rows [a, b) of a grid of 10^4 rows: at most about 2 log2 of the piece's length
  const std::vector<double> v = rows_of(10000, 3);
  for (int a : {0, 1, 17, 999, 5003})
    for (int b : {a + 1, a + 19, a + 2000, 10000}) {
      if (b > 10000) continue;
      EXPECT_LE(tree_of(v, a, b).nodes(), std::size_t(2 * std::log2(double(b - a) + 1) + 1))
          << a << ", " << b;
    }
}

TEST(RowTree, RowsOutOfOrderAndBadNumbersAreRefusedWithWhatIsWrong) {
  const std::vector<double> v = rows_of(10, 1);
  RowTree t = tree_of(v, 2, 5);
  try {
    t.add_row(6, v.data());
    FAIL() << "a row that skips one was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("do not follow the rows [2, 5)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(t.append(tree_of(v, 0, 3)), std::invalid_argument);
  EXPECT_THROW(t.append(RowTree(kWidth + 1)), std::invalid_argument);
  std::vector<double> numbers = tree_of(v, 0, 3).packed();
  EXPECT_THROW(RowTree::unpacked(kWidth, numbers.data(), numbers.size() - 1),
               std::invalid_argument);
  numbers[0] = 0.5;  // a level that is not whole
  EXPECT_THROW(RowTree::unpacked(kWidth, numbers.data(), numbers.size()), std::invalid_argument);
  numbers[0] = 1, numbers[1] = -1;
  EXPECT_THROW(RowTree::unpacked(kWidth, numbers.data(), numbers.size()), std::invalid_argument);
  EXPECT_THROW(RowTree(0), std::invalid_argument);
}

}  // namespace
}  // namespace thinfsi::fluid
