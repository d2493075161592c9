#include "fluid/row_tree.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thinfsi::fluid {

namespace {

std::int64_t node_begin(int level, std::int64_t index) {
  return index << level;
}
std::int64_t node_end(int level, std::int64_t index) {
  return (index + 1) << level;
}

}  // namespace

RowTree::RowTree(int width) : width_(width) {
  if (width < 1)
    throw std::invalid_argument("RowTree: " + std::to_string(width) +
                                " numbers per row; give at least 1");
}

std::int64_t RowTree::row_begin() const {
  return empty() ? 0 : node_begin(nodes_.front().level, nodes_.front().index);
}

std::int64_t RowTree::row_end() const {
  return empty() ? 0 : node_end(nodes_.back().level, nodes_.back().index);
}

void RowTree::add_row(std::int64_t j, const double* values) {
  push({0, j}, values);
}

void RowTree::append(const RowTree& following) {
  if (following.width_ != width_)
    throw std::invalid_argument("RowTree::append: a tree of " + std::to_string(following.width_) +
                                " numbers per row to one of " + std::to_string(width_));
  for (std::size_t n = 0; n < following.nodes_.size(); ++n)
    push(following.nodes_[n], following.sums_.data() + n * std::size_t(width_));
}

void RowTree::push(Node node, const double* values) {
  if (node.index < 0 || node.level < 0 || node.level > 62 ||
      (!empty() && node_begin(node.level, node.index) != row_end()))
    throw std::invalid_argument("RowTree: rows [" +
                                std::to_string(node_begin(node.level, node.index)) + ", " +
                                std::to_string(node_end(node.level, node.index)) +
                                ") do not follow the rows [" + std::to_string(row_begin()) + ", " +
                                std::to_string(row_end()) + ") held; add rows in order");
  const std::size_t w = std::size_t(width_);
  nodes_.push_back(node);
  sums_.insert(sums_.end(), values, values + w);
  // Siblings (m, 2k) and (m, 2k + 1) become (m + 1, k): left + right, the only way it is made.
  while (nodes_.size() >= 2) {
    const Node right = nodes_.back(), left = nodes_[nodes_.size() - 2];
    if (left.level != right.level || left.index % 2 != 0 || right.index != left.index + 1) break;
    double* l = sums_.data() + (nodes_.size() - 2) * w;
    const double* r = l + w;
    for (std::size_t q = 0; q < w; ++q)
      l[q] = l[q] + r[q];
    nodes_.pop_back();
    sums_.resize(sums_.size() - w);
    nodes_.back() = {left.level + 1, left.index / 2};
  }
}

std::vector<double> RowTree::sum() const {
  const std::size_t w = std::size_t(width_);
  std::vector<double> s(w, 0.0);
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    for (std::size_t q = 0; q < w; ++q)
      s[q] = n == 0 ? sums_[q] : s[q] + sums_[n * w + q];
  return s;
}

std::vector<double> RowTree::packed() const {
  const std::size_t w = std::size_t(width_);
  std::vector<double> out;
  out.reserve(nodes_.size() * (2 + w));
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    out.push_back(double(nodes_[n].level));
    out.push_back(double(nodes_[n].index));
    out.insert(out.end(), sums_.begin() + std::ptrdiff_t(n * w),
               sums_.begin() + std::ptrdiff_t((n + 1) * w));
  }
  return out;
}

RowTree RowTree::unpacked(int width, const double* data, std::size_t n) {
  RowTree tree(width);
  const std::size_t per = 2 + std::size_t(width);
  if (n % per != 0)
    throw std::invalid_argument("RowTree: " + std::to_string(n) +
                                " numbers are not whole nodes of " + std::to_string(per) +
                                " (level, index and " + std::to_string(width) + " sums)");
  for (std::size_t at = 0; at < n; at += per) {
    const double level = data[at], index = data[at + 1];
    if (!(level >= 0 && level <= 62 && index >= 0 && index < std::ldexp(1.0, 62 - int(level))) ||
        level != std::floor(level) || index != std::floor(index))
      throw std::invalid_argument("RowTree: node " + std::to_string(at / per) + " has level " +
                                  std::to_string(level) + " and index " + std::to_string(index) +
                                  "; both must be whole and not negative, within 2^62 rows");
    tree.push({int(level), std::int64_t(index)}, data + at + 2);
  }
  return tree;
}

}  // namespace thinfsi::fluid
