// Uniform Cartesian grid and structure-of-arrays fields with halo cells.
//
// A field covers a grid of nx x ny cells with `ng` halo cells on every side. Cell (i, j),
// 0 <= i < nx, 0 <= j < ny, is interior; -ng <= i < nx + ng reaches the halo. A field may store
// a block of the grid only (Extent); filling the halo (boundary conditions, or a neighbour's
// cells in an MPI decomposition) is the driver's business.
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

// The cells a field stores: the block [i0, i0 + mx) x [j0, j0 + my) of the nx x ny grid with ng
// halo cells on every side. idx(i, j) takes the grid's (global) cell indices, so code that
// indexes globally works on a block wherever it stays inside the stored cells (stores()). The
// default block is the whole grid: a process that keeps a block of a decomposed grid stores
// only that block and its halo (docs/performance.md, "Scaling").
struct Extent {
  int nx = 0, ny = 0, ng = kHalo;      // the whole grid
  int i0 = 0, j0 = 0, mx = 0, my = 0;  // the stored block

  Extent() = default;
  Extent(int nx_, int ny_, int ng_ = kHalo) : nx(nx_), ny(ny_), ng(ng_), mx(nx_), my(ny_) {}
  // Columns [i0, i1) of rows [j0, j1) of the nx x ny grid, and their halo.
  static Extent block(int nx, int ny, int ng, int i0, int i1, int j0, int j1) {
    Extent e(nx, ny, ng);
    e.i0 = i0, e.j0 = j0, e.mx = i1 - i0, e.my = j1 - j0;
    return e;
  }
  bool whole() const { return i0 == 0 && j0 == 0 && mx == nx && my == ny; }

  int stride() const { return mx + 2 * ng; }
  std::size_t size() const { return std::size_t(stride()) * std::size_t(my + 2 * ng); }
  std::size_t idx(int i, int j) const {
    return std::size_t(j - j0 + ng) * std::size_t(stride()) + std::size_t(i - i0 + ng);
  }
  // Whether cell (i, j) is stored (the block or its halo).
  bool stores(int i, int j) const {
    return i >= i0 - ng && i < i0 + mx + ng && j >= j0 - ng && j < j0 + my + ng;
  }
};

// Row j of one array of a field, indexed by the grid's (global) column: row[i] is cell (i, j) for
// every stored i. It holds a pointer to the row's first stored cell, so that no pointer is ever
// formed outside the array (a pointer to cell (0, j) of a block that does not start at column 0
// would be).
template <class T>
struct GlobalRow {
  T* first = nullptr;  // cell (i_first, j)
  int i_first = 0;
  T& operator[](int i) const { return first[i - i_first]; }
  T* at(int i) const { return first + (i - i_first); }  // for i from i_first to the row's end
  operator GlobalRow<const T>() const { return {first, i_first}; }  // a row to read only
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
  // Row j of array k (j a stored row).
  GlobalRow<double> row(int k, int j) { return {(*this)[k] + first_of_row(j), ext.i0 - ext.ng}; }
  GlobalRow<const double> row(int k, int j) const {
    return {(*this)[k] + first_of_row(j), ext.i0 - ext.ng};
  }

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

 private:
  std::size_t first_of_row(int j) const { return ext.idx(ext.i0 - ext.ng, j); }
};

}  // namespace thinfsi::fluid