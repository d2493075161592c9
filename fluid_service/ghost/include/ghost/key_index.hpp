// Open-addressing map from a fixed-size int key to an index, for de-duplicating the ghost flux
// jobs when the band is rebuilt: no allocation per entry, storage kept between rebuilds, exact
// key equality.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace thinfsi::ghost {

template <std::size_t N>
class KeyIndex {
 public:
  // Empties the map, sized for about `expected` keys (reallocates only when it must grow).
  void reset(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected)
      cap *= 2;
    if (cap > keys_.size()) keys_.resize(cap), vals_.resize(cap);
    std::fill(vals_.begin(), vals_.end(), -1);
    mask_ = keys_.size() - 1;
  }
  // The index stored for `key`, or `fresh` (stored now, inserted = true) when the key is new.
  int find_or_insert(const std::array<int, N>& key, int fresh, bool& inserted) {
    for (std::size_t p = hash(key) & mask_;; p = (p + 1) & mask_) {
      if (vals_[p] < 0) {
        keys_[p] = key, vals_[p] = fresh, inserted = true;
        return fresh;
      }
      if (equal(keys_[p], key)) {
        inserted = false;
        return vals_[p];
      }
    }
  }

 private:
  // The ints two by two as 64-bit words, each times its own odd constant, the products added and
  // mixed: N / 2 independent multiplications rather than FNV-1a's chain of N. (Where a key lands,
  // not which index it finds: the jobs are the same whatever the hash.)
  static std::size_t hash(const std::array<int, N>& key) {
    static_assert(N <= 8, "KeyIndex hashes keys of at most 8 ints");
    constexpr std::uint64_t kOdd[4] = {0x9E3779B97F4A7C15u, 0xC2B2AE3D27D4EB4Fu,
                                       0x165667B19E3779F9u, 0xD6E8FEB86659FD93u};
    std::uint64_t h = 0;
    for (std::size_t k = 0; k < N; k += 2) {
      const std::uint64_t hi = std::uint32_t(key[k]);
      const std::uint64_t lo = k + 1 < N ? std::uint32_t(key[k + 1]) : 0u;
      h += ((hi << 32) | lo) * kOdd[k / 2];
    }
    h ^= h >> 31;
    h *= kOdd[0];
    return std::size_t(h ^ (h >> 29));
  }
  // Element by element, inlined (std::array's == calls memcmp).
  static bool equal(const std::array<int, N>& a, const std::array<int, N>& b) {
    bool same = true;
    for (std::size_t k = 0; k < N; ++k)
      same &= a[k] == b[k];
    return same;
  }
  std::vector<std::array<int, N>> keys_;
  std::vector<int> vals_;
  std::size_t mask_ = 0;
};

}  // namespace thinfsi::ghost