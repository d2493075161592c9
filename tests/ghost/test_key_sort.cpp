// sort_keys (ghost/key_sort.hpp) gives exactly std::sort's order of the (key, index) pairs: the
// causal order of the band's sweep, on which the ghost values' bits depend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ghost/key_sort.hpp"

namespace {

using thinfsi::ghost::KeyPair;

void expect_as_std_sort(std::vector<KeyPair> keys, const char* what) {
  std::vector<KeyPair> expected = keys, scratch;
  std::vector<int> counts;
  std::sort(expected.begin(), expected.end());
  thinfsi::ghost::sort_keys(keys, scratch, counts);
  ASSERT_EQ(keys.size(), expected.size()) << what;
  for (std::size_t k = 0; k < keys.size(); ++k)
    ASSERT_EQ(keys[k], expected[k]) << what << ": position " << k << " of " << keys.size();
}

TEST(KeySort, GivesStdSortsOrder) {
  std::mt19937_64 random(7);
  for (std::size_t n : {0, 1, 5, 63, 64, 65, 1000, 20000}) {
    std::uniform_real_distribution<double> spread(-3.0, 2.0);
    std::vector<KeyPair> keys;
    for (std::size_t b = 0; b < n; ++b)
      keys.emplace_back(spread(random), int(b));
    expect_as_std_sort(keys, "uniform keys");
    // distances of cells to a straight rod: many equal keys (a column of a vertical rod)
    for (std::size_t b = 0; b < n; ++b)
      keys[b].first = -std::abs(double(int(b % 17) - 8) * 0.25);
    expect_as_std_sort(keys, "equal keys");
    // keys bunched into a few narrow clusters (long buckets) and a far outlier
    for (std::size_t b = 0; b < n; ++b)
      keys[b].first = double(b % 3) + 1e-9 * spread(random);
    if (n > 0) keys[n / 2].first = 1e6;
    expect_as_std_sort(keys, "bunched keys");
    // the order of the indices does not matter to the result
    std::shuffle(keys.begin(), keys.end(), random);
    expect_as_std_sort(keys, "shuffled");
    // neighbours in floating point: keys one ulp apart
    for (std::size_t b = 0; b < n; ++b)
      keys[b] = {std::nextafter(1.0, 2.0 * double(b % 2)), int(n - b)};
    expect_as_std_sort(keys, "keys one ulp apart");
  }
}

TEST(KeySort, AnEmptyOrSingleKeyRangeIsSortedByIndex) {
  std::vector<KeyPair> keys;
  for (int b = 200; b > 0; --b)
    keys.emplace_back(0.5, b);
  expect_as_std_sort(keys, "one key");
}

}  // namespace
