// A banded matrix with an in-place LU factorisation with partial pivoting (the LAPACK dgbtf2/dgbtrs
// algorithm, written out). The rod's dofs numbered node by node couple at most 5 rows away, so its
// system matrices have kl = ku = 5 and a 153-dof rod factors in O(n kl (kl + ku)) operations.
#pragma once

#include <span>
#include <vector>

namespace thinfsi::rod {

class BandedMatrix {
 public:
  BandedMatrix() = default;
  BandedMatrix(int n, int kl, int ku);

  int size() const { return n_; }
  void set_zero();
  // A(i, j); |i - j| must lie within the band (checked only in debug builds).
  double& operator()(int i, int j) { return ab_[index(i, j)]; }
  double operator()(int i, int j) const { return ab_[index(i, j)]; }
  // Replaces row i and column i by those of the identity (a fixed dof).
  void eliminate(int i);

  // In place: LDL^T (no pivoting) when the matrix is symmetric positive definite -- the Newmark
  // Jacobian M / (beta dt^2) + K is, unless the rod buckles at a large dt -- else LU with partial
  // pivoting. Returns -1 on success, else the first column whose pivot is exactly zero
  // (singular). Only the lower band is read by LDL^T: the caller assembles a symmetric matrix.
  int factor();
  // LU with partial pivoting only (for non-symmetric matrices).
  int factor_lu();
  // Solves A x = b in place after factor() or factor_lu().
  void solve(std::span<double> b) const;
  bool used_ldlt() const { return ldlt_; }

 private:
  int index(int i, int j) const { return j * ld_ + kv_ + i - j; }
  int n_ = 0, kl_ = 0, ku_ = 0, kv_ = 0, ld_ = 0;
  bool factor_ldlt();          // false (matrix garbled) when a pivot is not positive
  std::vector<double> ab_;     // column-major band storage with kl extra rows for the pivoting fill
  std::vector<double> low_;    // LDL^T factors, row i: L(i, i - kl) .. L(i, i - 1), d_i
  std::vector<double> inv_d_;  // 1 / d_i (multiplications off the critical path of divisions)
  std::vector<int> piv_;
  bool ldlt_ = false;
};

}  // namespace thinfsi::rod
namespace thinfsi::rod {

// Block LDL^T of a symmetric positive definite block-tridiagonal matrix with 3x3 blocks (the rod's
// matrices: element e couples only nodes e and e + 1), read from a BandedMatrix (kl, ku >= 5):
//   S_0 = A_00,  G_i = S_i^-1 A_i,i+1,  S_i+1 = A_i+1,i+1 - A_i,i+1^T G_i,
// then L y = b: y_i = b_i - G_i-1^T y_i-1; x_N = S_N^-1 y_N, x_i = S_i^-1 y_i - G_i x_i+1.
// The 3x3 work is independent entry by entry, so it runs at a fraction of the latency-bound
// scalar band factorisation's time.
class BlockTridiagonal3 {
 public:
  // False (nothing usable) when the size is not a multiple of 3 or a pivot block is not positive
  // definite; then use BandedMatrix::factor().
  bool factor(const BandedMatrix& A);
  void solve(std::span<double> b) const;

 private:
  int nb_ = 0;
  std::vector<double> sinv_, g_;  // 9 per block row, row-major
};

}  // namespace thinfsi::rod