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
    std::size_t h = 1469598103934665603u;  // FNV-1a over the ints
    for (int v : key)
      h = (h ^ std::size_t(std::uint32_t(v))) * 1099511628211u;
    for (std::size_t p = h & mask_;; p = (p + 1) & mask_) {
      if (vals_[p] < 0) {
        keys_[p] = key, vals_[p] = fresh, inserted = true;
        return fresh;
      }
      if (keys_[p] == key) {
        inserted = false;
        return vals_[p];
      }
    }
  }

 private:
  std::vector<std::array<int, N>> keys_;
  std::vector<int> vals_;
  std::size_t mask_ = 0;
};

}  // namespace thinfsi::ghost