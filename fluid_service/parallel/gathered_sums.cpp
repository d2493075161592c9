#include "gathered_sums.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace thinfsi::fluid_parallel {

std::vector<double> GatheredSums::packed() const {
  std::vector<double> out{least, double(failed.size())};
  out.insert(out.end(), failed.begin(), failed.end());
  const std::vector<double> nodes = rows.packed();
  out.insert(out.end(), nodes.begin(), nodes.end());
  return out;
}

GatheredSums GatheredSums::unpacked(const std::vector<double>& v) {
  const std::size_t n = v.size() >= 2 && v[1] >= 0 ? std::size_t(v[1]) : 0;
  if (v.size() < 2 || v[1] != double(n) || n % 2 != 0 || 2 + n > v.size())
    throw std::logic_error("fluid ranks: " + std::to_string(v.size()) +
                           " numbers of row sums are not a dt_CFL, failures and rows");
  try {
    return {v[0],
            {v.begin() + 2, v.begin() + std::ptrdiff_t(2 + n)},
            thinfsi::fluid::RowTree::unpacked(kPerRow, v.data() + 2 + n, v.size() - 2 - n)};
  } catch (const std::invalid_argument& e) {
    throw std::logic_error(std::string("fluid ranks: the row sums' nodes: ") + e.what());
  }
}

void GatheredSums::join(const GatheredSums& next) {
  least = std::min(least, next.least);
  failed.insert(failed.end(), next.failed.begin(), next.failed.end());
  rows.append(next.rows);
}

void join_packed(std::vector<double>& to, const std::vector<double>& next) {
  GatheredSums run = GatheredSums::unpacked(to);
  run.join(GatheredSums::unpacked(next));
  to = run.packed();
}

}  // namespace thinfsi::fluid_parallel
