// Banded LU with partial pivoting (see banded.hpp).
#include "rod/banded.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace thinfsi::rod {

BandedMatrix::BandedMatrix(int n, int kl, int ku)
    : n_(n),
      kl_(kl),
      ku_(ku),
      kv_(kl + ku),
      ld_(2 * kl + ku + 1),
      ab_(static_cast<size_t>(n) * static_cast<size_t>(2 * kl + ku + 1), 0.0),
      piv_(static_cast<size_t>(n), 0) {}

void BandedMatrix::set_zero() {
  std::fill(ab_.begin(), ab_.end(), 0.0);
}

void BandedMatrix::eliminate(int i) {
  for (int j = std::max(0, i - kl_); j <= std::min(n_ - 1, i + ku_); ++j)
    (*this)(i, j) = 0;
  for (int r = std::max(0, i - ku_); r <= std::min(n_ - 1, i + kl_); ++r)
    (*this)(r, i) = 0;
  (*this)(i, i) = 1;
}

int BandedMatrix::factor() {
  if (kl_ == ku_) {
    if (factor_ldlt()) return -1;  // works on a copy: the band is intact for LU on failure
  }
  return factor_lu();
}

// A = L D L^T, L unit lower with kl subdiagonals (stored in the lower band), D on the diagonal.
// Row by row: u_j = a_ij - sum_k u_k L_jk (k < j in the band), L_ij = u_j / d_j,
// d_i = a_ii - sum_j u_j L_ij. The band is copied to rows of kl + 1 contiguous entries first
// (row i holds columns i - kl .. i), which keeps the inner loops short and unit-stride.
bool BandedMatrix::factor_ldlt() {
  ldlt_ = true;
  if (kl_ > 32) return ldlt_ = false;
  const int w = kl_ + 1;
  low_.resize(static_cast<size_t>(n_) * w);
  inv_d_.resize(n_);
  for (int i = 0; i < n_; ++i)
    for (int j = std::max(0, i - kl_); j <= i; ++j)
      low_[i * w + j - i + kl_] = (*this)(i, j);
  for (int i = 0; i < n_; ++i) {
    double* Li = &low_[i * w + kl_ - i];  // Li[j] = L(i, j)
    const int i0 = std::max(0, i - kl_);
    double d = Li[i];
    double u[32];  // u_j = L(i, j) d_j, the numerators
    for (int j = i0; j < i; ++j) {
      const double* Lj = &low_[j * w + kl_ - j];
      double s = Li[j];
      for (int k = std::max(i0, j - kl_); k < j; ++k)
        s -= u[k - i0] * Lj[k];
      u[j - i0] = s;
      Li[j] = s * inv_d_[j];
      d -= s * Li[j];
    }
    if (!(d > 0) || !std::isfinite(d)) return ldlt_ = false;
    Li[i] = d;
    inv_d_[i] = 1 / d;
  }
  return true;
}

int BandedMatrix::factor_lu() {
  ldlt_ = false;
  // Column j: pick the largest of rows j..j+kl, swap it up, eliminate below. ju tracks the last
  // column the row swaps have reached (U gains up to kl extra superdiagonals).
  int ju = 0;
  for (int j = 0; j < n_; ++j) {
    const int km = std::min(kl_, n_ - 1 - j);
    int jp = 0;
    double best = std::abs((*this)(j, j));
    for (int i = 1; i <= km; ++i) {
      const double v = std::abs((*this)(j + i, j));
      if (v > best) best = v, jp = i;
    }
    piv_[j] = j + jp;
    if (best == 0.0) return j;
    ju = std::max(ju, std::min(j + ku_ + jp, n_ - 1));
    if (jp != 0) {
      for (int c = j; c <= ju; ++c)
        std::swap((*this)(j, c), (*this)(j + jp, c));
    }
    const double inv = 1.0 / (*this)(j, j);
    for (int i = 1; i <= km; ++i)
      (*this)(j + i, j) *= inv;
    for (int c = j + 1; c <= ju; ++c) {
      const double u = (*this)(j, c);
      if (u == 0.0) continue;
      for (int i = 1; i <= km; ++i)
        (*this)(j + i, c) -= (*this)(j + i, j) * u;
    }
  }
  return -1;
}

void BandedMatrix::solve(std::span<double> b) const {
  assert(static_cast<int>(b.size()) == n_);
  if (ldlt_) {
    const int w = kl_ + 1;
    for (int i = 0; i < n_; ++i) {  // L y = b
      const double* Li = &low_[i * w + kl_ - i];
      double s = b[i];
      for (int k = std::max(0, i - kl_); k < i; ++k)
        s -= Li[k] * b[k];
      b[i] = s;
    }
    for (int i = 0; i < n_; ++i)
      b[i] *= inv_d_[i];                 // D z = y
    for (int i = n_ - 1; i >= 0; --i) {  // L^T x = z: subtract column i of L^T from the rows above
      const double* Li = &low_[i * w + kl_ - i];
      const double bi = b[i];
      for (int k = std::max(0, i - kl_); k < i; ++k)
        b[k] -= Li[k] * bi;
    }
    return;
  }
  for (int j = 0; j < n_ - 1; ++j) {  // L y = P b
    const int km = std::min(kl_, n_ - 1 - j);
    if (piv_[j] != j) std::swap(b[j], b[piv_[j]]);
    const double bj = b[j];
    for (int i = 1; i <= km; ++i)
      b[j + i] -= (*this)(j + i, j) * bj;
  }
  for (int j = n_ - 1; j >= 0; --j) {  // U x = y, U with kl + ku superdiagonals
    b[j] /= (*this)(j, j);
    const double bj = b[j];
    for (int i = std::max(0, j - kv_); i < j; ++i)
      b[i] -= (*this)(i, j) * bj;
  }
}

}  // namespace thinfsi::rod
namespace thinfsi::rod {

namespace {

// Inverse of a symmetric 3x3 matrix s (row-major) into inv; false unless positive definite
// (leading principal minors > 0).
bool inverse_spd3(const double* s, double* inv) {
  const double m1 = s[0], m2 = s[0] * s[4] - s[1] * s[3];
  const double c00 = s[4] * s[8] - s[5] * s[7], c01 = s[5] * s[6] - s[3] * s[8],
               c02 = s[3] * s[7] - s[4] * s[6];
  const double det = s[0] * c00 + s[1] * c01 + s[2] * c02;
  if (!(m1 > 0 && m2 > 0 && det > 0) || !std::isfinite(det)) return false;
  const double r = 1 / det;
  inv[0] = c00 * r, inv[3] = c01 * r, inv[6] = c02 * r;
  inv[1] = (s[2] * s[7] - s[1] * s[8]) * r;
  inv[4] = (s[0] * s[8] - s[2] * s[6]) * r;
  inv[7] = (s[1] * s[6] - s[0] * s[7]) * r;
  inv[2] = (s[1] * s[5] - s[2] * s[4]) * r;
  inv[5] = (s[2] * s[3] - s[0] * s[5]) * r;
  inv[8] = (s[0] * s[4] - s[1] * s[3]) * r;
  return true;
}

}  // namespace

bool BlockTridiagonal3::factor(const BandedMatrix& A) {
  const int n = A.size();
  if (n % 3 != 0) return false;
  nb_ = n / 3;
  sinv_.resize(9 * size_t(nb_));
  g_.resize(9 * size_t(nb_));
  double s[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      s[3 * a + b] = A(a, b);
  for (int i = 0;; ++i) {
    double* si = &sinv_[9 * size_t(i)];
    if (!inverse_spd3(s, si)) return false;
    if (i + 1 == nb_) return true;
    double c[9];  // A_i,i+1
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        c[3 * a + b] = A(3 * i + a, 3 * i + 3 + b);
    double* g = &g_[9 * size_t(i)];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        g[3 * a + b] = si[3 * a] * c[b] + si[3 * a + 1] * c[3 + b] + si[3 * a + 2] * c[6 + b];
    for (int a = 0; a < 3; ++a)  // S_i+1 = A_i+1,i+1 - C^T G
      for (int b = 0; b < 3; ++b)
        s[3 * a + b] = A(3 * i + 3 + a, 3 * i + 3 + b) -
                       (c[a] * g[b] + c[3 + a] * g[3 + b] + c[6 + a] * g[6 + b]);
  }
}

void BlockTridiagonal3::solve(std::span<double> b) const {
  for (int i = 1; i < nb_; ++i) {  // y_i = b_i - G_i-1^T y_i-1
    const double* g = &g_[9 * size_t(i - 1)];
    const double* y = &b[3 * size_t(i - 1)];
    for (int a = 0; a < 3; ++a)
      b[3 * i + a] -= g[a] * y[0] + g[3 + a] * y[1] + g[6 + a] * y[2];
  }
  double next[3] = {0, 0, 0};
  for (int i = nb_ - 1; i >= 0; --i) {  // x_i = S_i^-1 y_i - G_i x_i+1
    const double* si = &sinv_[9 * size_t(i)];
    const double y[3] = {b[3 * i], b[3 * i + 1], b[3 * i + 2]};
    for (int a = 0; a < 3; ++a) {
      double x = si[3 * a] * y[0] + si[3 * a + 1] * y[1] + si[3 * a + 2] * y[2];
      if (i + 1 < nb_) {
        const double* g = &g_[9 * size_t(i)];
        x -= g[3 * a] * next[0] + g[3 * a + 1] * next[1] + g[3 * a + 2] * next[2];
      }
      b[3 * i + a] = x;
    }
    for (int a = 0; a < 3; ++a)
      next[a] = b[3 * i + a];
  }
}

}  // namespace thinfsi::rod