// The Euler solver: the row sweeps of the spatial operator L(U) and the midpoint RK2 step.
//
// One stage: fill the halo, then per row j of the interior
//   (a) y slopes of row j+1 and the y fluxes of face row j+1/2 (a rolling window of two rows),
//   (b) x slopes and x fluxes of row j,
//   (c) R_ij = (F_{i-1/2} - F_{i+1/2}) / dx + (G_{j-1/2} - G_{j+1/2}) / dy.
// Without a stage hook, (d) the stage update U = U0 + c dt R of row j follows at once, R made
// from the face fluxes in cache where the update needs it: no field of R, one pass over memory
// less. The sweep reads the primitives
// W = (rho, u, v, p) of rows j-2..j+2, converted from U row by row into a window of five rows
// just before the update of row j-2 could change them: no field of W either. A thread's chunk
// converts the two rows below and above it (its neighbours' rows) before any thread updates,
// behind a barrier. With a hook, which reads W and corrects R before the update, W and R are
// fields and the update a pass of its own; both run the same conversion and update_row(), so
// the bits are the same either way.
// Threads take contiguous chunks of rows; a chunk recomputes the one face row it shares with its
// neighbour, so each R_ij is the same sum in the same order whatever the thread count.
#include "fluid/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <utility>

#include "fluid/fluxes.hpp"
#include "fluid/muscl.hpp"
#include "fluid/row_tree.hpp"

namespace thinfsi::fluid {
namespace {

using Row4 = std::array<std::vector<double>, 4>;

void resize(Row4& r, int n) {
  for (auto& a : r)
    a.assign(std::size_t(n), 0.0);
}

// The primitives of `len` cells from a conserved row: W = (rho, u, v, p), p from rho E; one
// division a cell (1/rho): stage_primitive() of each cell.
void to_primitive_row(const double* r, const double* mu, const double* mv, const double* E,
                      double* wr, double* wu, double* wv, double* wp, int len, double g1) {
#pragma omp simd
  for (int i = 0; i < len; ++i) {
    const Primitive w = stage_primitive({r[i], mu[i], mv[i], E[i]}, g1);
    wr[i] = w.rho, wu[i] = w.u, wv[i] = w.v, wp[i] = w.p;
  }
}

// Row j of W, indexed by the grid's column i (the stored columns).
struct RowPtr {
  const double *r, *u, *v, *p;  // pointers to cell (i_first, j), a stored cell of the row
  int i_first;
  RowPtr(const double* r_, const double* u_, const double* v_, const double* p_, int i_first_)
      : r(r_), u(u_), v(v_), p(p_), i_first(i_first_) {}
  RowPtr(const Field4& W, int j) : i_first(W.ext.i0 - W.ext.ng) {
    r = W.row(0, j).first, u = W.row(1, j).first, v = W.row(2, j).first, p = W.row(3, j).first;
  }
  Primitive at(int i) const {
    const int k = i - i_first;
    return {r[k], u[k], v[k], p[k]};
  }
  Primitive at_swapped(int i) const {  // y frame
    const int k = i - i_first;
    return {r[k], v[k], u[k], p[k]};
  }
};

// The sweep's rows of W from a field (with a stage hook, or a row exchange).
struct FieldRows {
  const Field4& W;
  void load(int) const {}
  RowPtr operator()(int j) const { return RowPtr(W, j); }
};

// The sweep's rows of W for a chunk [j0, j1), converted from U on demand: rows j0-2 .. j1-1 in a
// ring of five (the sweep of row j reads rows j-2 .. j+2), rows j1 and j1+1 apart, converted
// before the barrier (another thread updates them).
struct PrimWindow {
  const Field4* U = nullptr;
  double g1 = 0;
  int j0 = 0, j1 = 0, stride = 0, ng = 0;
  std::vector<double> buf;  // 7 rows of 4 components of `stride` cells

  explicit PrimWindow(const Extent& e)
      : stride(e.stride()), ng(e.ng), buf(7 * 4 * std::size_t(e.stride())) {}
  const double* slot(int j) const {
    const int k = j >= j1 ? 5 + (j - j1) : (j - j0 + 2) % 5;
    return buf.data() + std::size_t(k) * 4 * std::size_t(stride);
  }
  void load(int j) {
    if (j < j0 || j >= j1) return;  // converted before the barrier
    convert(j);
  }
  void convert(int j) {
    const std::size_t n = U->ext.idx(-ng, j);
    double* w = const_cast<double*>(slot(j));
    const std::size_t m = std::size_t(stride);
    to_primitive_row((*U)[0] + n, (*U)[1] + n, (*U)[2] + n, (*U)[3] + n, w, w + m, w + 2 * m,
                     w + 3 * m, stride, g1);
  }
  RowPtr operator()(int j) const {  // (pointers to column 0, inside the slot: the whole grid)
    const double* w = slot(j) + ng;
    const std::size_t m = std::size_t(stride);
    return {w, w + m, w + 2 * m, w + 3 * m, 0};
  }
};

// Asks for row j of the four components of F, columns [i0, i1), to come into the cache while the
// row kernels compute (they are bound by their chains, not by memory): the sweep's passes over
// the fields (a row's conversion to primitives, its update) then find it there.
inline void prefetch_row(const Field4& F, int j, int i0, int i1, bool for_writing) {
  const Extent& e = F.ext;  // (the stored rows and columns only)
  if (j < e.j0 - e.ng || j >= e.j0 + e.my + e.ng) return;
  i0 = std::max(i0, e.i0 - e.ng), i1 = std::min(i1, e.i0 + e.mx + e.ng);
  for (int k = 0; k < 4; ++k) {
    const GlobalRow<const double> row = F.row(k, j);
    for (int i = i0; i < i1; i += 8)  // a 64-byte line
      for_writing ? __builtin_prefetch(row.at(i), 1, 2) : __builtin_prefetch(row.at(i), 0, 2);
  }
}

// Per-thread scratch rows. Index k of an x-slope row holds cell k - 1 (cells -1..nx). sx, sy: the
// slopes (toward the right or top face); sxl, syl: those toward the left or bottom face, for a
// two-sided limiter only.
struct Scratch {
  Row4 sx, sxl, fx, sy[2], syl[2], gy[2];
  std::vector<double> halves;  // a flux's first half on a block of faces (face_fluxes)
  PrimWindow window;
  explicit Scratch(const Extent& e) : window(e) {
    const int nx = e.nx;
    resize(sx, nx + 2), resize(sxl, nx + 2), resize(fx, nx + 1);
    for (int k = 0; k < 2; ++k)
      resize(sy[k], nx), resize(syl[k], nx), resize(gy[k], nx);
  }
};

// The row kernels are flattened: every call in them (limiter, flux functor) is inlined, so
// the loops vectorise.
#define THINFSI_FLATTEN [[gnu::flatten]]

// The columns [i0, i1) a sweep covers (the whole grid's, or a block's).
struct Cols {
  int i0, i1;
};

// The faces a flux in two halves (fluid/flux.hpp) takes a loop at a time: its first half's rows
// (12 for Roe, 12 KB) stay in L1.
constexpr int kFaceBlock = 128;

// The fluxes of faces [f_begin, f_end): face(f) gives the two states at face f, put(f, F) stores
// the flux. A flux in two halves runs them as two loops over each block of kFaceBlock faces, the
// first half's results in `halves` between them: the operations of one call, so the same bits.
template <class Flux, class Face, class Put>
THINFSI_FLATTEN void face_fluxes(int f_begin, int f_end, const Gas& gas_in, const Face& face,
                                 const Put& put, std::vector<double>& halves) {
  // A copy the loops' stores cannot alias, so that the constants of the gas (1/(gamma - 1), ...)
  // are computed once, not in each iteration.
  const Gas gas = gas_in;
  if constexpr (FluxInHalves<Flux>) {
    using Waves = typename Flux::Waves;
    constexpr int kRows = Waves::kRows;
    if (halves.size() < std::size_t(kRows) * kFaceBlock)
      halves.assign(std::size_t(kRows) * kFaceBlock, 0.0);
    double* rows[kRows];
    for (int k = 0; k < kRows; ++k)
      rows[k] = halves.data() + std::size_t(k) * kFaceBlock;
    for (int b = f_begin; b < f_end; b += kFaceBlock) {
      const int e = std::min(b + kFaceBlock, f_end);
#pragma omp simd
      for (int f = b; f < e; ++f) {
        const FaceStates lr = face(f);
        Flux::waves(lr.left, lr.right, gas).store(rows, f - b);
      }
      if constexpr (requires(const Primitive& w, const Waves& k, double& holds) {
                      Flux::from_waves(w, w, k, gas, holds);
                      Flux::fallback(w, w, k, gas);
                    }) {
        // a flux with a fallback (Roe's: HLLE where the linearisation is not physical): the
        // loop's min-reduction says whether any face of the block needs it, and only then are
        // the block's faces asked one by one, those that need it made again
        double least = 1;
#pragma omp simd reduction(min : least)
        for (int f = b; f < e; ++f) {
          const FaceStates lr = face(f);
          double holds = 1;
          put(f, Flux::from_waves(lr.left, lr.right, Waves::load(rows, f - b), gas, holds));
          least = std::min(least, holds);
        }
        for (int f = b; !(least > 0.0) && f < e; ++f) {
          const FaceStates lr = face(f);
          const Waves k = Waves::load(rows, f - b);
          double holds = 1;
          Flux::from_waves(lr.left, lr.right, k, gas, holds);
          if (holds <= 0.0) put(f, Flux::fallback(lr.left, lr.right, k, gas));
        }
      } else {
#pragma omp simd
        for (int f = b; f < e; ++f) {
          const FaceStates lr = face(f);
          put(f, Flux::from_waves(lr.left, lr.right, Waves::load(rows, f - b), gas));
        }
      }
    }
  } else {
    const Flux flux;
#pragma omp simd
    for (int f = f_begin; f < f_end; ++f) {
      const FaceStates lr = face(f);
      put(f, flux(lr.left, lr.right, gas));
    }
  }
}

// Limited y slopes of row j (in the y frame: u <-> v), from rows j-1, j, j+1; a two-sided
// limiter's slopes toward the bottom faces into sl.
template <class Limit, class Rows>
THINFSI_FLATTEN void y_slopes(const Rows& W, int j, const Gas& gas, Row4& s, Row4& sl, Cols c0) {
  const RowPtr m = W(j - 1), c = W(j), p = W(j + 1);
  double *s0 = s[0].data(), *s1 = s[1].data(), *s2 = s[2].data(), *s3 = s[3].data();
  if constexpr (Limit::kTwoSided) {
    double *l0 = sl[0].data(), *l1 = sl[1].data(), *l2 = sl[2].data(), *l3 = sl[3].data();
#pragma omp simd
    for (int i = c0.i0; i < c0.i1; ++i) {
      const Slopes d =
          limited_slopes<Limit>(m.at_swapped(i), c.at_swapped(i), p.at_swapped(i), gas);
      s0[i] = d.right.rho, s1[i] = d.right.u, s2[i] = d.right.v, s3[i] = d.right.p;
      l0[i] = d.left.rho, l1[i] = d.left.u, l2[i] = d.left.v, l3[i] = d.left.p;
    }
  } else {
#pragma omp simd
    for (int i = c0.i0; i < c0.i1; ++i) {
      const Primitive d =
          limited_slope<Limit>(m.at_swapped(i), c.at_swapped(i), p.at_swapped(i), gas);
      s0[i] = d.rho, s1[i] = d.u, s2[i] = d.v, s3[i] = d.p;
    }
  }
}

// Fluxes G of the face row between rows j-1 (slopes sb toward their top faces) and j (slopes st
// toward their bottom faces), in the x frame.
template <class Flux, class Rows>
THINFSI_FLATTEN void y_face_fluxes(const Rows& W, int j, const Row4& sb, const Row4& st,
                                   const Gas& gas, Row4& g, Cols c, std::vector<double>& halves) {
  const RowPtr b = W(j - 1), t = W(j);
  const double *b0 = sb[0].data(), *b1 = sb[1].data(), *b2 = sb[2].data(), *b3 = sb[3].data();
  const double *t0 = st[0].data(), *t1 = st[1].data(), *t2 = st[2].data(), *t3 = st[3].data();
  double *g0 = g[0].data(), *g1 = g[1].data(), *g2 = g[2].data(), *g3 = g[3].data();
  const auto face = [=](int i) -> FaceStates {
    const Primitive wb = b.at_swapped(i), wt = t.at_swapped(i);
    return {{wb.rho + 0.5 * b0[i], wb.u + 0.5 * b1[i], wb.v + 0.5 * b2[i], wb.p + 0.5 * b3[i]},
            {wt.rho - 0.5 * t0[i], wt.u - 0.5 * t1[i], wt.v - 0.5 * t2[i], wt.p - 0.5 * t3[i]}};
  };
  const auto put = [=](int i, const Conserved& f) {
    g0[i] = f.rho, g1[i] = f.mv, g2[i] = f.mu, g3[i] = f.E;  // rotate back to (x, y)
  };
  face_fluxes<Flux>(c.i0, c.i1, gas, face, put, halves);
}

// x slopes and x fluxes of row j: fx[f] is the flux through the face between cells f-1 and f.
template <class Flux, class Limit, class Rows>
THINFSI_FLATTEN void x_fluxes(const Rows& W, int j, const Gas& gas, Scratch& s, Cols c) {
  const RowPtr w = W(j);
  double *s0 = s.sx[0].data() + 1, *s1 = s.sx[1].data() + 1, *s2 = s.sx[2].data() + 1,
         *s3 = s.sx[3].data() + 1;
  // The slopes toward the left faces: those of a two-sided limiter, else the same.
  double *l0 = s0, *l1 = s1, *l2 = s2, *l3 = s3;
  if constexpr (Limit::kTwoSided) {
    l0 = s.sxl[0].data() + 1, l1 = s.sxl[1].data() + 1, l2 = s.sxl[2].data() + 1,
    l3 = s.sxl[3].data() + 1;
#pragma omp simd
    for (int i = c.i0 - 1; i <= c.i1; ++i) {
      const Slopes d = limited_slopes<Limit>(w.at(i - 1), w.at(i), w.at(i + 1), gas);
      s0[i] = d.right.rho, s1[i] = d.right.u, s2[i] = d.right.v, s3[i] = d.right.p;
      l0[i] = d.left.rho, l1[i] = d.left.u, l2[i] = d.left.v, l3[i] = d.left.p;
    }
  } else {
#pragma omp simd
    for (int i = c.i0 - 1; i <= c.i1; ++i) {
      const Primitive d = limited_slope<Limit>(w.at(i - 1), w.at(i), w.at(i + 1), gas);
      s0[i] = d.rho, s1[i] = d.u, s2[i] = d.v, s3[i] = d.p;
    }
  }
  double *f0 = s.fx[0].data(), *f1 = s.fx[1].data(), *f2 = s.fx[2].data(), *f3 = s.fx[3].data();
  const auto face = [=](int f) -> FaceStates {
    const Primitive wl = w.at(f - 1), wr = w.at(f);
    return {{wl.rho + 0.5 * s0[f - 1], wl.u + 0.5 * s1[f - 1], wl.v + 0.5 * s2[f - 1],
             wl.p + 0.5 * s3[f - 1]},
            {wr.rho - 0.5 * l0[f], wr.u - 0.5 * l1[f], wr.v - 0.5 * l2[f], wr.p - 0.5 * l3[f]}};
  };
  const auto put = [=](int f, const Conserved& q) {
    f0[f] = q.rho, f1[f] = q.mu, f2[f] = q.mv, f3[f] = q.E;
  };
  face_fluxes<Flux>(c.i0, c.i1 + 1, gas, face, put, s.halves);
}

// The residual of a row: from its rows r[k] (a field of R, which a stage hook has corrected),
// or, in the fused sweep, made from the face fluxes where the update needs it, (F_{i-1/2} -
// F_{i+1/2}) / dx + (G_{j-1/2} - G_{j+1/2}) / dy, the same operations as the rows of R, so the
// same bits. Component k: row(k)(i).
struct ResidualRows {
  std::array<GlobalRow<const double>, 4> r;
  GlobalRow<const double> row(int k) const { return r[std::size_t(k)]; }
};
struct ResidualOfFluxes {
  std::array<const double*, 4> fx, glo, ghi;  // x fluxes, y fluxes below and above (column 0)
  double idx, idy;
  struct Row {
    const double *fx, *glo, *ghi;
    double idx, idy;
    double operator[](int i) const { return (fx[i] - fx[i + 1]) * idx + (glo[i] - ghi[i]) * idy; }
  };
  Row row(int k) const {
    const std::size_t q = std::size_t(k);
    return {fx[q], glo[q], ghi[q], idx, idy};
  }
};

// The stage update of row j, U = U0 + c_dt R (b == 0) or U = a U0 + b (U + c_dt R), from the
// residual r (ResidualRows or ResidualOfFluxes), in one pass over the row: the four components
// and the positivity check of the values just made. With `save`, U0 is U itself: the row of U is
// copied into *save first. Returns whether every cell of the row is physical (rho > 0, 0 < p <
// inf; NaN fails the comparisons).
template <class Residual>
bool update_row(Field4& U, const Field4* U0, Field4* save, const Residual& r, double c_dt, double a,
                double b, double g1, int j, Cols c) {
  const GlobalRow<double> u0r = U.row(0, j), u1r = U.row(1, j), u2r = U.row(2, j),
                          u3r = U.row(3, j);
  const Field4& from = save ? *save : *U0;
  const GlobalRow<const double> o0 = from.row(0, j), o1 = from.row(1, j), o2 = from.row(2, j),
                                o3 = from.row(3, j);
  if (save) {  // U^n, in cache
    for (int k = 0; k < 4; ++k) {
      const GlobalRow<double> u = U.row(k, j);
      std::copy(u.at(c.i0), u.at(c.i1), save->row(k, j).at(c.i0));
    }
  }
  const auto r0 = r.row(0), r1 = r.row(1), r2 = r.row(2), r3 = r.row(3);
  int row_ok = 1;
#pragma omp simd reduction(& : row_ok)
  for (int i = c.i0; i < c.i1; ++i) {
    double q[4];
    if (b == 0) {
      q[0] = o0[i] + c_dt * r0[i];
      q[1] = o1[i] + c_dt * r1[i];
      q[2] = o2[i] + c_dt * r2[i];
      q[3] = o3[i] + c_dt * r3[i];
    } else {
      q[0] = a * o0[i] + b * (u0r[i] + c_dt * r0[i]);
      q[1] = a * o1[i] + b * (u1r[i] + c_dt * r1[i]);
      q[2] = a * o2[i] + b * (u2r[i] + c_dt * r2[i]);
      q[3] = a * o3[i] + b * (u3r[i] + c_dt * r3[i]);
    }
    u0r[i] = q[0], u1r[i] = q[1], u2r[i] = q[2], u3r[i] = q[3];
    const double p = g1 * (q[3] - 0.5 * (q[1] * q[1] + q[2] * q[2]) / q[0]);
    row_ok &= (q[0] > 0) & (p > 0) & (p < INFINITY);
  }
  return row_ok != 0;
}

}  // namespace

// What the fused sweep needs for the update of a row (update_row's arguments).
struct detail::StageUpdate {
  Field4* U;
  const Field4* U0;
  Field4* save;
  double c_dt, a, b, g1;
};

// Where a sweep over a block of columns leaves the pieces of the boundary outflow that other
// blocks of the same rows add (Solver::continue_row_sums); null for the whole grid.
struct BlockFaces {
  double *edges, *bottom, *top;  // per row 8 (left, right); per column 4 (row 0; row ny - 1)
};

namespace {

// Residual of rows [j0, j1), into R; with `fused`, into a row buffer and then the update of the
// row (the result: whether every updated row is physical).
// Also writes, for each row j, the outflow of the four conserved quantities through the domain
// boundary faces of that row (left and right; bottom for row 0, top for row ny - 1) into
// boundary[4 j .. 4 j + 3], per unit span.
// W gives the rows of primitives; W.load(j) comes before the first use of row j.
template <class Flux, class Limit, class Rows>
bool residual_rows(const Grid& grid, const Gas& gas, const Extent& e, Rows& W, Field4& R, int j0,
                   int j1, Cols c, Scratch& s, double* boundary, const BlockFaces* block,
                   const detail::StageUpdate* fused) {
  const double idx = 1.0 / grid.dx, idy = 1.0 / grid.dy;
  const int nx = e.nx;
  bool ok = true;
  int below = 0, here = 1;  // which of s.sy holds the slopes of row j-1 / row j
  for (int j = j0 - 2; j <= j0 + 1; ++j)
    W.load(j);
  // The slopes toward the bottom faces of row k: a two-sided limiter's own, else the same.
  auto bottom = [&](int k) -> const Row4& { return Limit::kTwoSided ? s.syl[k] : s.sy[k]; };
  y_slopes<Limit>(W, j0 - 1, gas, s.sy[below], s.syl[below], c);
  y_slopes<Limit>(W, j0, gas, s.sy[here], s.syl[here], c);
  y_face_fluxes<Flux>(W, j0, s.sy[below], bottom(here), gas, s.gy[0], c, s.halves);
  for (int j = j0; j < j1; ++j) {
    // the rows the next iteration's conversion and update read, while this one computes
    if constexpr (requires { W.U; })
      if (j + 3 < j1 + 2) prefetch_row(*W.U, j + 3, c.i0 - e.ng, c.i1 + e.ng, false);
    if (fused && j + 1 < j1)
      prefetch_row(fused->save ? *fused->save : *fused->U0, j + 1, c.i0, c.i1, fused->save);
    W.load(j + 2);  // before the update of row j; rows j-2, j-1 are updated already
    y_slopes<Limit>(W, j + 1, gas, s.sy[below], s.syl[below], c);  // row j-1 is no longer needed
    y_face_fluxes<Flux>(W, j + 1, s.sy[here], bottom(below), gas, s.gy[1], c, s.halves);
    x_fluxes<Flux, Limit>(W, j, gas, s, c);
    ResidualOfFluxes res{{}, {}, {}, idx, idy};
    for (int k = 0; k < 4; ++k) {
      const double* fx = s.fx[std::size_t(k)].data();
      const double* glo = s.gy[0][std::size_t(k)].data();
      const double* ghi = s.gy[1][std::size_t(k)].data();
      res.fx[std::size_t(k)] = fx, res.glo[std::size_t(k)] = glo, res.ghi[std::size_t(k)] = ghi;
      if (!fused) {  // a row of R for the hook; the fused update makes it from the fluxes
        const GlobalRow<double> r = R.row(k, j);
        const ResidualOfFluxes::Row rk = res.row(k);
#pragma omp simd
        for (int i = c.i0; i < c.i1; ++i)
          r[i] = rk[i];
      }
      if (block) {  // the pieces; continue_row_sums adds them as the lines below do
        block->edges[8 * std::size_t(j) + std::size_t(k)] = fx[c.i0];
        block->edges[8 * std::size_t(j) + 4 + std::size_t(k)] = fx[c.i1];
        for (int i = c.i0; j == 0 && i < c.i1; ++i)
          block->bottom[4 * std::size_t(i) + std::size_t(k)] = glo[i];
        for (int i = c.i0; j == e.ny - 1 && i < c.i1; ++i)
          block->top[4 * std::size_t(i) + std::size_t(k)] = ghi[i];
        continue;
      }
      double out = (fx[nx] - fx[0]) * grid.dy;
      if (j == 0)
        for (int i = 0; i < nx; ++i)
          out -= glo[i] * grid.dx;
      if (j == e.ny - 1)
        for (int i = 0; i < nx; ++i)
          out += ghi[i] * grid.dx;
      boundary[4 * std::size_t(j) + std::size_t(k)] = out;
    }
    if (fused)
      ok &= update_row(*fused->U, fused->U0, fused->save, res, fused->c_dt, fused->a, fused->b,
                       fused->g1, j, c);
    std::swap(below, here);
    std::swap(s.gy[0], s.gy[1]);
  }
  return ok;
}

// Contiguous chunk of rows for thread t of nt.
std::pair<int, int> chunk(int n, int t, int nt) {
  return {int(std::int64_t(n) * t / nt), int(std::int64_t(n) * (t + 1) / nt)};
}

}  // namespace

struct Solver::Impl {
  int threads = 1;
  std::vector<Scratch> scratch;
};

Solver::Solver(const Grid& grid, const Gas& gas, const Boundaries& bc, const SolverOptions& options)
    : Solver(grid, gas, bc, options, Extent(grid.nx, grid.ny, kHalo)) {}

Solver::Solver(const Grid& grid, const Gas& gas, const Boundaries& bc, const SolverOptions& options,
               const Extent& storage)
    : grid_(grid), gas_(gas), bc_(bc), options_(options), impl_(std::make_unique<Impl>()) {
  if (grid.nx < 1 || grid.ny < 1)
    throw std::invalid_argument("grid: nx and ny must be at least 1 (got " +
                                std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + ")");
  if (!(grid.dx > 0) || !(grid.dy > 0))
    throw std::invalid_argument("grid: the cell sizes dx and dy must be positive");
  if (!(gas.gamma > 1)) throw std::invalid_argument("gas: gamma must be greater than 1");
  if (!(options.cfl > 0 && options.cfl <= 1))
    throw std::invalid_argument("numerics: cfl must be in (0, 1], got " +
                                std::to_string(options.cfl));
  check_boundaries(bc);
  const Extent& e = storage;
  if (e.nx != grid.nx || e.ny != grid.ny || e.ng != kHalo || e.i0 < 0 || e.j0 < 0 || e.mx < 1 ||
      e.my < 1 || e.i0 + e.mx > grid.nx || e.j0 + e.my > grid.ny)
    throw std::invalid_argument(
        "Solver: the stored block, columns [" + std::to_string(e.i0) + ", " +
        std::to_string(e.i0 + e.mx) + ") of rows [" + std::to_string(e.j0) + ", " +
        std::to_string(e.j0 + e.my) + ") of a " + std::to_string(e.nx) + " x " +
        std::to_string(e.ny) + " grid with " + std::to_string(e.ng) + " halo cells, is not a " +
        "block of the " + std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
        " grid with " + std::to_string(kHalo) + "; give Extent::block of this grid");
  U_ = Field4(e), U0_ = Field4(e);  // W_ and R_ only for a stage hook or a row exchange
  boundary_rows_.assign(4 * std::size_t(grid.ny), 0.0);
  row_begin_ = e.j0, row_end_ = e.j0 + e.my, col_begin_ = e.i0, col_end_ = e.i0 + e.mx;
  impl_->threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  impl_->threads = std::max(1, std::min(impl_->threads, grid.ny));
  for (int t = 0; t < impl_->threads; ++t)
    impl_->scratch.emplace_back(e);
}

Solver::~Solver() = default;

void Solver::set_rows(int row_begin, int row_end, RowExchange* exchange) {
  if (row_begin < 0 || row_end > grid_.ny || row_end - row_begin < kHalo)
    throw std::invalid_argument("Solver::set_rows: rows [" + std::to_string(row_begin) + ", " +
                                std::to_string(row_end) + ") of " + std::to_string(grid_.ny) +
                                ": a block needs at least " + std::to_string(kHalo) +
                                " rows inside the grid; use fewer processes");
  const Extent& e = U_.ext;
  if (!e.whole() && (row_begin != e.j0 || row_end != e.j0 + e.my))
    throw std::invalid_argument("Solver::set_rows: rows [" + std::to_string(row_begin) + ", " +
                                std::to_string(row_end) + "), but the solver stores rows [" +
                                std::to_string(e.j0) + ", " + std::to_string(e.j0 + e.my) +
                                ") only; give the stored block");
  row_begin_ = row_begin, row_end_ = row_end, exchange_ = exchange;
}

void Solver::set_block(int row_begin, int row_end, int col_begin, int col_end,
                       RowExchange* exchange) {
  if (col_begin < 0 || col_end > grid_.nx || col_end - col_begin < kHalo)
    throw std::invalid_argument("Solver::set_block: columns [" + std::to_string(col_begin) + ", " +
                                std::to_string(col_end) + ") of " + std::to_string(grid_.nx) +
                                ": a block needs at least " + std::to_string(kHalo) +
                                " columns inside the grid; use fewer blocks along x");
  if (col_end - col_begin < grid_.nx && grid_.ny < 2)
    throw std::invalid_argument("Solver::set_block: a grid of one row is not split into columns");
  const Extent& e = U_.ext;
  if (!e.whole() && (col_begin != e.i0 || col_end != e.i0 + e.mx))
    throw std::invalid_argument("Solver::set_block: columns [" + std::to_string(col_begin) + ", " +
                                std::to_string(col_end) + "), but the solver stores columns [" +
                                std::to_string(e.i0) + ", " + std::to_string(e.i0 + e.mx) +
                                ") only; give the stored block");
  set_rows(row_begin, row_end, exchange);
  col_begin_ = col_begin, col_end_ = col_end;
  if (col_end - col_begin < grid_.nx) {
    edge_rows_.assign(8 * std::size_t(grid_.ny), 0.0);
    bottom_faces_.assign(4 * std::size_t(grid_.nx), 0.0);
    top_faces_.assign(4 * std::size_t(grid_.nx), 0.0);
  }
}

// The interior cells the solver stores: the whole grid's, or a block's with the interior cells
// of its halo.
namespace {
Cols stored_cols(const Extent& e) {
  return {std::max(0, e.i0 - e.ng), std::min(e.nx, e.i0 + e.mx + e.ng)};
}
Cols stored_rows(const Extent& e) {
  return {std::max(0, e.j0 - e.ng), std::min(e.ny, e.j0 + e.my + e.ng)};
}
}  // namespace

void Solver::set_initial(const std::function<Primitive(double, double)>& w0) {
  const Cols rows = stored_rows(U_.ext), cols = stored_cols(U_.ext);
  for (int j = rows.i0; j < rows.i1; ++j)
    for (int i = cols.i0; i < cols.i1; ++i)
      U_.set_cons(i, j, to_conserved(w0(grid_.xc(i), grid_.yc(j)), gas_));
  check_state(U_, 0);
}

double Solver::stable_dt() const {
  const double g = gas_.gamma, idx = 1.0 / grid_.dx, idy = 1.0 / grid_.dy;
  const bool sum = options_.cfl_form == CflForm::kSum;
  double rate = 0;  // largest signal speed over cell size
#pragma omp parallel for num_threads(impl_->threads) reduction(max : rate) schedule(static)
  for (int j = row_begin_; j < row_end_; ++j) {
    const GlobalRow<const double> r = U_.row(0, j), mu = U_.row(1, j), mv = U_.row(2, j),
                                  E = U_.row(3, j);
    double row = 0;  // a max is exact in any order: the SIMD reduction gives the same bits
#pragma omp simd reduction(max : row)
    for (int i = col_begin_; i < col_end_; ++i) {
      const double ir = 1.0 / r[i];  // one division a cell: this loop is division-bound
      const double u = mu[i] * ir, v = mv[i] * ir;
      const double p = (g - 1) * (E[i] - 0.5 * r[i] * (u * u + v * v));
      const double c = std::sqrt(g * p * ir);
      const double sx = (std::abs(u) + c) * idx, sy = (std::abs(v) + c) * idy;
      const double s = sum ? sx + sy : (sx > sy ? sx : sy);
      row = row > s ? row : s;
    }
    rate = std::max(rate, row);
  }
  return rate > 0 ? options_.cfl / rate : std::numeric_limits<double>::infinity();
}

bool Solver::compute_residual(Field4& U, Field4& R, const detail::StageUpdate* fused) {
  fill_halo(bc_, gas_, U);
  if (exchange_) exchange_->conserved(U);
  const Extent& e = U.ext;
  const double g1 = gas_.gamma - 1;
  // The plain solver converts W row by row inside the sweep; a hook or an exchange needs W whole.
  const bool window = fused && !hook_ && !exchange_ && e.whole();
  if (!window) {
    if (W_.c[0].empty()) W_ = Field4(e);
    const int rows = row_end_ - row_begin_ + 2 * e.ng;  // own rows and their halo rows
#pragma omp parallel for num_threads(impl_->threads) schedule(static)
    for (int jj = row_begin_; jj < row_begin_ + rows; ++jj) {
      // Own columns and their halo (cells col_begin_ - ng .. col_end_ + ng of row jj - ng).
      const std::size_t n = e.idx(col_begin_ - e.ng, jj - e.ng);
      to_primitive_row(U[0] + n, U[1] + n, U[2] + n, U[3] + n, W_[0] + n, W_[1] + n, W_[2] + n,
                       W_[3] + n, col_end_ - col_begin_ + 2 * e.ng, g1);
    }
    if (exchange_) exchange_->primitives(W_);
    if (hook_) hook_->before_fluxes(grid_, W_);
  }
  int bad = 0;
  // One sweep of the stage with the flux and the limiter of the options as types.
  auto sweep = [&](auto flux, auto limit) {
    using Flux = decltype(flux);
    using Limit = decltype(limit);
    const int nt = impl_->threads;
#pragma omp parallel num_threads(nt) reduction(| : bad)
    {
      const int t = omp_get_thread_num();
      auto [j0, j1] = chunk(row_end_ - row_begin_, t, nt);
      j0 += row_begin_, j1 += row_begin_;
      Scratch& s = impl_->scratch[std::size_t(t)];
      const BlockFaces faces{edge_rows_.data(), bottom_faces_.data(), top_faces_.data()};
      const BlockFaces* block = edge_rows_.empty() ? nullptr : &faces;
      const Cols cols{col_begin_, col_end_};
      if (window) {
        PrimWindow& w = s.window;
        w.U = &U, w.g1 = g1, w.j0 = j0, w.j1 = j1;
        if (j1 > j0)
          for (int j : {j0 - 2, j0 - 1, j1, j1 + 1})  // the neighbours' rows, before they change
            w.convert(j);
#pragma omp barrier
        if (j1 > j0)
          bad |= !residual_rows<Flux, Limit>(grid_, gas_, e, w, R, j0, j1, cols, s,
                                             boundary_rows_.data(), block, fused);
      } else if (j1 > j0) {
        FieldRows w{W_};
        bad |= !residual_rows<Flux, Limit>(grid_, gas_, e, w, R, j0, j1, cols, s,
                                           boundary_rows_.data(), block, fused);
      }
    }
  };
  with_flux(options_.flux, [&](auto flux) {
    with_limiter(options_.limiter, [&](auto limit) { sweep(flux, limit); });
  });
  if (hook_) hook_->correct_residual(grid_, W_, R);
  return bad == 0;
}

bool Solver::update(const Field4& U0, const Field4& R, double c_dt, double a, double b, Field4& U,
                    Field4* save) {
  const double g1 = gas_.gamma - 1;
  int bad = 0;
#pragma omp parallel for num_threads(impl_->threads) schedule(static) reduction(| : bad)
  for (int j = row_begin_; j < row_end_; ++j) {
    bad |= !update_row(U, &U0, save,
                       ResidualRows{{R.row(0, j), R.row(1, j), R.row(2, j), R.row(3, j)}}, c_dt, a,
                       b, g1, j, Cols{col_begin_, col_end_});
  }
  return bad == 0;
}

void Solver::check_state(const Field4& U, int stage, bool advanced) const {
  const Extent& e = U.ext;
  const double g1 = gas_.gamma - 1;
  int bad_row = e.ny;
#pragma omp parallel for num_threads(impl_->threads) reduction(min : bad_row) schedule(static)
  for (int j = row_begin_; j < row_end_; ++j) {
    const GlobalRow<const double> r = U.row(0, j), mu = U.row(1, j), mv = U.row(2, j),
                                  E = U.row(3, j);
    bool ok = true;
    for (int i = col_begin_; i < col_end_; ++i) {
      const double p = g1 * (E[i] - 0.5 * (mu[i] * mu[i] + mv[i] * mv[i]) / r[i]);
      ok &= (r[i] > 0) & (p > 0) & std::isfinite(p) & std::isfinite(mu[i]) & std::isfinite(mv[i]);
    }
    if (!ok) bad_row = std::min(bad_row, j);
  }
  if (bad_row == e.ny) return;
  for (int i = col_begin_; i < col_end_; ++i) {
    const Primitive w = to_primitive(U.cons(i, bad_row), gas_);
    const bool ok =
        w.rho > 0 && w.p > 0 && std::isfinite(w.p) && std::isfinite(w.u) && std::isfinite(w.v);
    if (ok) continue;
    std::ostringstream msg;
    msg << "non-physical state in cell (" << i << ", " << bad_row << ") at x = " << grid_.xc(i)
        << ", y = " << grid_.yc(bad_row) << " in step " << steps_ + (advanced ? 0 : 1)
        << " (from time " << (advanced ? t_ - last_dt_ : t_) << ")"
        << (stage ? ", RK stage " + std::to_string(stage) : std::string()) << ": rho = " << w.rho
        << ", u = " << w.u << ", v = " << w.v << ", p = " << w.p
        << ". Lower the CFL number, use a more robust flux (hllc or efm), or check the initial "
           "and boundary states.";
    throw NonPhysicalState(msg.str(), i, bad_row, t_, steps_, stage);
  }
}

namespace {
[[noreturn]] void elsewhere(long step, int stage) {
  throw NonPhysicalElsewhere("non-physical state in another block of rows in step " +
                             std::to_string(step) + ", RK stage " + std::to_string(stage));
}
// One stage in the Shu-Osher form U^(k) = a U^n + b (U^(k-1) + c dt L(U^(k-1))); b == 0 stands
// for U^(k) = U^n + c dt L(U^(k-1)). w: the stage's weight in U^{n+1} - U^n = dt sum w_k L_k.
struct RkStage {
  double c, a, b, w;
};

const std::vector<RkStage>& rk_stages(TimeIntegrator t) {
  static const std::vector<RkStage> midpoint{{0.5, 0, 0, 0}, {1, 0, 0, 1}};
  static const std::vector<RkStage> ssp2{{1, 0, 0, 0.5}, {1, 0.5, 0.5, 0.5}};
  static const std::vector<RkStage> ssp3{
      {1, 0, 0, 1.0 / 6}, {1, 0.75, 0.25, 1.0 / 6}, {1, 1.0 / 3, 2.0 / 3, 2.0 / 3}};
  switch (t) {
    case TimeIntegrator::kSspRK2:
      return ssp2;
    case TimeIntegrator::kSspRK3:
      return ssp3;
    default:
      return midpoint;
  }
}
}  // namespace

TimeIntegrator parse_time_integrator(const std::string& name) {
  for (TimeIntegrator t :
       {TimeIntegrator::kMidpointRK2, TimeIntegrator::kSspRK2, TimeIntegrator::kSspRK3})
    if (name == time_integrator_name(t)) return t;
  throw std::invalid_argument("unknown time integrator '" + name +
                              "'; choose one of: midpoint_rk2 (the paper's, the default), "
                              "ssp_rk2, ssp_rk3");
}

const char* time_integrator_name(TimeIntegrator t) {
  switch (t) {
    case TimeIntegrator::kSspRK2:
      return "ssp_rk2";
    case TimeIntegrator::kSspRK3:
      return "ssp_rk3";
    default:
      return "midpoint_rk2";
  }
}

Limiter parse_limiter(const std::string& name) {
  for (Limiter l : {Limiter::kVanLeer, Limiter::kMC, Limiter::kKoren})
    if (name == limiter_name(l)) return l;
  throw std::invalid_argument("unknown limiter '" + name +
                              "'; choose one of: van_leer (the paper's, the default), mc, koren");
}

const char* limiter_name(Limiter l) {
  switch (l) {
    case Limiter::kMC:
      return "mc";
    case Limiter::kKoren:
      return "koren";
    default:
      return "van_leer";
  }
}

// The slopes of cell c from its neighbours m and p with this solver's limiter (muscl.hpp).
Slopes Solver::limited_slopes(const Primitive& m, const Primitive& c, const Primitive& p) const {
  return with_limiter(options_.limiter, [&](auto limit) {
    return fluid::limited_slopes<decltype(limit)>(m, c, p, gas_);
  });
}

namespace {
// One call of the flux a face, not the sweeps' face_fluxes (a flux in two halves as two loops):
// on faces given as arrays that takes 3 x as long (bench_ghost BM_GhostFluxes, 160 against 55 us).
template <class Flux>
THINFSI_FLATTEN void flux_loop(const Primitive* left, const Primitive* right, Conserved* out,
                               std::size_t n, const Gas& gas) {
  const Flux flux;
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k)
    out[k] = flux(left[k], right[k], gas);
}
template <class Limit>
THINFSI_FLATTEN void slope_loop(const Primitive* m, const Primitive* c, const Primitive* p,
                                Slopes* out, std::size_t n, const Gas& gas) {
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k)
    out[k] = fluid::limited_slopes<Limit>(m[k], c[k], p[k], gas);
}
}  // namespace

void Solver::face_fluxes(const Primitive* left, const Primitive* right, Conserved* out,
                         std::size_t n) const {
  with_flux(options_.flux,
            [&](auto flux) { flux_loop<decltype(flux)>(left, right, out, n, gas_); });
}

void Solver::limited_slopes(const Primitive* m, const Primitive* c, const Primitive* p, Slopes* out,
                            std::size_t n) const {
  with_limiter(options_.limiter,
               [&](auto limit) { slope_loop<decltype(limit)>(m, c, p, out, n, gas_); });
}

void Solver::restore_step_start() {
  const Extent& e = U_.ext;
  const Cols rows = stored_rows(e), cols = stored_cols(e);
  for (int k = 0; k < 4; ++k)
    for (int j = rows.i0; j < rows.i1; ++j)
      std::copy(U0_[k] + e.idx(cols.i0, j), U0_[k] + e.idx(cols.i1, j), U_[k] + e.idx(cols.i0, j));
  t_ = start_.t, steps_ = start_.steps, last_dt_ = start_.last_dt;
  last_boundary_outflow_ = start_.outflow;
  start_.valid = false;  // (undone)
}

void Solver::undo_step() {
  if (start_.valid) restore_step_start();
}

void Solver::step(double dt) {
  start_.valid = false;  // (a step refused for its dt below leaves nothing to undo)
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("Solver::step: dt must be positive and finite, got " +
                                std::to_string(dt));
  // A step that fails leaves the state as it was: U^n is back from U0_, the clock unchanged.
  start_ = {t_, last_dt_, steps_, last_boundary_outflow_, true};
  // Without a hook each stage's update is fused into its sweep (compute_residual); with one, R
  // is a field, corrected by the hook before the update. The first stage keeps U^n in U0_.
  const double g1 = gas_.gamma - 1;
  if (hook_ && R_.c[0].empty()) R_ = Field4(U_.ext);
  const std::vector<RkStage>& stages = rk_stages(options_.time_integrator);
  // Blocks that settle after the step do not vote; this block's first failure waits here.
  const bool later = exchange_ && exchange_->settles_after_step();
  std::exception_ptr failed;
  Conserved outflow;  // sum of w_k times the stages' boundary outflows
  bool any = false;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const RkStage& st = stages[k];
    const bool first = k == 0, last = k + 1 == stages.size();
    const int stage = int(k) + 1;
    const detail::StageUpdate up{
        &U_, first ? nullptr : &U0_, first ? &U0_ : nullptr, st.c * dt, st.a, st.b, g1};
    bool ok = compute_residual(U_, R_, hook_ ? nullptr : &up);
    // U^{n+1} - U^n = dt sum_k w_k L(U^(k-1)), so the step's boundary outflow is dt times the
    // same sum of the stages' face fluxes (each summed row by row, the rows in a RowTree: the same
    // on any thread count and process grid).
    if (st.w != 0) {
      RowTree rows(4);
      for (int j = row_begin_; j < row_end_; ++j)
        rows.add_row(j, boundary_rows_.data() + 4 * std::size_t(j));
      const std::vector<double> s = rows.sum();
      const Conserved out{s[0], s[1], s[2], s[3]};
      const Conserved term = st.w == 1 ? out : st.w * out;
      outflow = any ? outflow + term : term, any = true;
    }
    if (hook_) ok = update(first ? U_ : U0_, R_, up.c_dt, st.a, st.b, U_, up.save);
    if (hook_) hook_->after_update(grid_, U_);
    if (last) last_boundary_outflow_ = dt * outflow, t_ += dt, ++steps_, last_dt_ = dt;
    if (later) {
      if (!ok && !failed) try {
          check_state(U_, stage, last);  // (unless a hook repaired it)
        } catch (const NonPhysicalState&) {
          failed = std::current_exception();
        }
      continue;
    }
    bool voted = false;
    try {
      if (!ok)
        check_state(U_, stage, last);  // finds the cell and throws (unless a hook repaired it)
      voted = true;  // every block votes once: a block that throws here votes "not ok" below
      if (exchange_ && !exchange_->all_ok(true)) elsewhere(last ? steps_ : steps_ + 1, stage);
    } catch (...) {
      if (exchange_ && !voted) exchange_->all_ok(false);
      restore_step_start();
      throw;
    }
  }
  if (failed) {
    restore_step_start();
    std::rethrow_exception(failed);
  }
}

// The two whole-field sums below go row by row in parallel, then add the rows' sums in the
// fixed pairwise tree of RowTree: the same bits on any thread count and process grid.
Conserved Solver::totals() const {
  RowTree tree(4);
  const std::vector<Conserved> rows = row_totals();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Conserved& q = rows[r];
    const double v[4] = {q.rho, q.mu, q.mv, q.E};
    tree.add_row(row_begin_ + std::int64_t(r), v);
  }
  const std::vector<double> s = tree.sum();
  return grid_.cell_volume() * Conserved{s[0], s[1], s[2], s[3]};
}

std::vector<Conserved> Solver::row_totals() const {
  const Extent& e = U_.ext;
  std::vector<Conserved> rows(std::size_t(row_end_ - row_begin_));
#pragma omp parallel for num_threads(impl_->threads) schedule(static)
  for (int j = row_begin_; j < row_end_; ++j) {
    const GlobalRow<const double> r = U_.row(0, j), mu = U_.row(1, j), mv = U_.row(2, j),
                                  E = U_.row(3, j);
    Conserved q;  // four independent sums in one pass
    for (int i = 0; i < e.nx; ++i)
      q.rho += r[i], q.mu += mu[i], q.mv += mv[i], q.E += E[i];
    rows[std::size_t(j - row_begin_)] = q;
  }
  return rows;
}

double Solver::last_relative_change() const {
  if (steps_ == 0) return 0;
  RowTree tree(2);
  const std::vector<std::array<double, 2>> rows = row_changes();
  for (std::size_t r = 0; r < rows.size(); ++r)
    tree.add_row(row_begin_ + std::int64_t(r), rows[r].data());
  const std::vector<double> s = tree.sum();
  return s[0] / s[1];
}

std::vector<std::array<double, 2>> Solver::row_changes() const {
  const Extent& e = U_.ext;
  std::vector<std::array<double, 2>> rows(std::size_t(row_end_ - row_begin_));
#pragma omp parallel for num_threads(impl_->threads) schedule(static)
  for (int j = row_begin_; j < row_end_; ++j) {
    const GlobalRow<const double> a = U_.row(0, j), b = U0_.row(0, j);
    double change[2] = {0, 0}, total[2] = {0, 0};  // even and odd cells: four chains of adds
    int i = 0;
    for (; i + 1 < e.nx; i += 2) {
      change[0] += std::abs(a[i] - b[i]), total[0] += b[i];
      change[1] += std::abs(a[i + 1] - b[i + 1]), total[1] += b[i + 1];
    }
    if (i < e.nx) change[0] += std::abs(a[i] - b[i]), total[0] += b[i];
    rows[std::size_t(j - row_begin_)] = {change[0] + change[1], total[0] + total[1]};
  }
  return rows;
}

std::vector<double> Solver::row_outflow() const {
  return {boundary_rows_.begin() + 4 * std::ptrdiff_t(row_begin_),
          boundary_rows_.begin() + 4 * std::ptrdiff_t(row_end_)};
}

Conserved Solver::face_flux(const Primitive& left, const Primitive& right) const {
  return with_flux(options_.flux, [&](auto flux) { return flux(left, right, gas_); });
}

Conserved Solver::stencil_flux(const Primitive& s0, const Primitive& s1, const Primitive& s2,
                               const Primitive& s3) const {
  const FaceStates f = with_limiter(options_.limiter, [&](auto limit) {
    return reconstruct_face<decltype(limit)>(s0, s1, s2, s3, gas_);
  });
  return face_flux(f.left, f.right);
}

}  // namespace thinfsi::fluid