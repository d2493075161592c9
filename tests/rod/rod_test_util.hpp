// Small helpers shared by the rod tests.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "rod/rod.hpp"

namespace rodtest {

inline double max_abs(const Eigen::VectorXd& v) {
  double m = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    m = std::max(m, std::abs(v[i]));
  return m;
}

// The paper's flexible-case material and section: E = 6e9 Pa, rho = 1000 kg/m^3, A = 1e-3 m^2,
// I = 2.25e-9 m^4, thickness 3e-3 m.
inline thinfsi::rod::RodParams paper_params(int n_elements, thinfsi::rod::Vec2 a = {0, 0},
                                            thinfsi::rod::Vec2 b = {1, 0}) {
  thinfsi::rod::RodParams p;
  p.material = {6.0e9, 1000.0};
  p.section = {1.0e-3, 2.25e-9, 3.0e-3};
  p.nodes = thinfsi::rod::straight_nodes(a, b, n_elements);
  return p;
}

}  // namespace rodtest
