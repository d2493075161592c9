// Uniform Cartesian grid and structure-of-arrays fields with halo cells.
//
// A Block is a rectangle of nx x ny cells with `ng` halo cells on every side. Cell (i, j),
// 0 <= i < nx, 0 <= j < ny, is interior; -ng <= i < nx + ng reaches the halo. The kernel works on
// one block; filling the halo (boundary conditions, or a neighbour's cells in a future MPI
// decomposition) is the driver's business.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "fluid/gas.hpp"

namespace thinfsi::fluid {

inline constexpr int kHalo = 2;  // MUSCL: a face needs two cells on each side

struct Grid {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0;  // lower-left corner of the domain
  double dx = 0, dy = 0;

  double xc(int i) const { return x0 + (i + 0.5) * dx; }  // cell centers
  double yc(int j) const { return y0 + (j + 0.5) * dy; }
  double cell_volume() const { return dx * dy; }
};

struct Extent {
  int nx = 0, ny = 0, ng = kHalo;

  int stride() const { return nx + 2 * ng; }
  std::size_t size() const { return std::size_t(stride()) * std::size_t(ny + 2 * ng); }
  std::size_t idx(int i, int j) const {
    return std::size_t(j + ng) * std::size_t(stride()) + std::size_t(i + ng);
  }
};

// Four scalar arrays over a block with halo. As conserved variables: rho, rho u, rho v, rho E.
// As primitives: rho, u, v, p.
struct Field4 {
  Extent ext;
  std::array<std::vector<double>, 4> c;

  Field4() = default;
  explicit Field4(Extent e) : ext(e) {
    for (auto& a : c)
      a.assign(e.size(), 0.0);
  }
  double* operator[](int k) { return c[std::size_t(k)].data(); }
  const double* operator[](int k) const { return c[std::size_t(k)].data(); }

  Conserved cons(int i, int j) const {
    const std::size_t n = ext.idx(i, j);
    return {c[0][n], c[1][n], c[2][n], c[3][n]};
  }
  void set_cons(int i, int j, const Conserved& q) {
    const std::size_t n = ext.idx(i, j);
    c[0][n] = q.rho, c[1][n] = q.mu, c[2][n] = q.mv, c[3][n] = q.E;
  }
  Primitive prim(int i, int j) const {
    const std::size_t n = ext.idx(i, j);
    return {c[0][n], c[1][n], c[2][n], c[3][n]};
  }
  void set_prim(int i, int j, const Primitive& w) {
    const std::size_t n = ext.idx(i, j);
    c[0][n] = w.rho, c[1][n] = w.u, c[2][n] = w.v, c[3][n] = w.p;
  }
};

}  // namespace thinfsi::fluid