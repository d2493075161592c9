// Sorting the band's cells by their causal key (GhostFluid::rebuild): the same order as
// std::sort of the (key, index) pairs, in about linear time. The keys are distances within the
// band, spread over a short range, so a counting pass into as many buckets as keys (the bucket
// a monotone function of the key) leaves a few keys to a bucket, which an insertion sort orders.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace thinfsi::ghost {

using KeyPair = std::pair<double, int>;

// Sorts `keys` ascending by (key, index), exactly as std::sort would (the pairs are distinct
// when the indices are). `scratch` and `counts` keep their memory from one call to the next.
inline void sort_keys(std::vector<KeyPair>& keys, std::vector<KeyPair>& scratch,
                      std::vector<int>& counts) {
  const std::size_t n = keys.size();
  if (n < 64) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  double lo = keys[0].first, hi = keys[0].first;
  for (const KeyPair& k : keys)
    lo = std::min(lo, k.first), hi = std::max(hi, k.first);
  if (!(hi > lo)) {  // one key (or NaN): the indices decide
    std::sort(keys.begin(), keys.end());
    return;
  }
  // bucket(k) = floor((k - lo) * scale): a subtraction and a product by a positive constant,
  // each rounded, never reverse two keys, so the buckets are in key order.
  const double scale = double(n - 1) / (hi - lo);
  auto bucket = [&](double k) {
    const double b = (k - lo) * scale;
    return std::min(n - 1, b > 0 ? std::size_t(b) : std::size_t(0));
  };
  counts.assign(n + 1, 0);
  for (const KeyPair& k : keys)
    ++counts[bucket(k.first) + 1];
  for (std::size_t b = 0; b < n; ++b)
    counts[b + 1] += counts[b];
  scratch.resize(n);
  for (const KeyPair& k : keys)
    scratch[std::size_t(counts[bucket(k.first)]++)] = k;
  // counts[b] is now the end of bucket b. Each bucket holds its keys in index order; most are
  // short (an insertion sort), a long one (keys bunched together) gets std::sort.
  std::size_t begin = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t end = std::size_t(counts[b]);
    if (end - begin > 32) {
      std::sort(scratch.begin() + std::ptrdiff_t(begin), scratch.begin() + std::ptrdiff_t(end));
      begin = end;
      continue;
    }
    for (std::size_t i = begin + 1; i < end; ++i) {
      const KeyPair x = scratch[i];
      std::size_t j = i;
      for (; j > begin && x < scratch[j - 1]; --j)
        scratch[j] = scratch[j - 1];
      scratch[j] = x;
    }
    begin = end;
  }
  keys.swap(scratch);
}

}  // namespace thinfsi::ghost
