// The banded solver, Newton-Raphson's quadratic convergence, its failure mode, and the paper's
// flexible case at the coupled time step.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "rod/banded.hpp"
#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

TEST(RodBanded, LuMatchesDenseSolveOnIndefiniteMatrix) {
  const int n = 40, kl = 5, ku = 5;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  thinfsi::rod::BandedMatrix B(n, kl, ku);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j) {
      const double v = u(gen);  // no diagonal dominance: pivoting is needed
      B(i, j) = v, D(i, j) = v;
    }
  Eigen::VectorXd b = Eigen::VectorXd::Random(n), x = b;
  ASSERT_EQ(B.factor_lu(), -1);
  B.solve({x.data(), size_t(n)});
  const Eigen::VectorXd xd = D.fullPivLu().solve(b);
  const double err = (x - xd).norm() / xd.norm();
  std::printf("  banded LU vs dense: relative difference %.1e\n", err);
  EXPECT_LT(err, 1e-10);  // cond(D) ~ 1e2..1e3 here; backward-stable LU gives ~1e-13
}

// Symmetric matrices: positive definite ones take LDL^T, indefinite ones fall back to LU; both
// must agree with a dense solve (tolerance as above).
TEST(RodBanded, SymmetricPathsMatchDenseSolve) {
  const int n = 40, kd = 5;
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double shift : {12.0, 0.5}) {  // 12: diagonally dominant (SPD); 0.5: indefinite
    thinfsi::rod::BandedMatrix B(n, kd, kd);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = i; j <= std::min(n - 1, i + kd); ++j) {
        const double v = u(gen) + (i == j ? shift : 0.0);
        B(i, j) = B(j, i) = v, D(i, j) = D(j, i) = v;
      }
    Eigen::VectorXd b = Eigen::VectorXd::Random(n), x = b;
    ASSERT_EQ(B.factor(), -1);
    EXPECT_EQ(B.used_ldlt(), shift > 1);
    B.solve({x.data(), size_t(n)});
    const Eigen::VectorXd xd = D.fullPivLu().solve(b);
    const double err = (x - xd).norm() / xd.norm();
    std::printf("  symmetric, %s: %s, relative difference %.1e\n", shift > 1 ? "SPD" : "indefinite",
                B.used_ldlt() ? "LDL^T" : "LU fallback", err);
    EXPECT_LT(err, 1e-10) << shift;
  }
}

// The 3x3 block-tridiagonal LDL^T used for the rod's SPD systems, against a dense solve; an
// indefinite matrix must be refused (the caller then falls back to the banded factorisations).
TEST(RodBanded, BlockTridiagonalMatchesDenseSolve) {
  const int n = 45;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double shift : {14.0, 0.3}) {
    thinfsi::rod::BandedMatrix B(n, 5, 5);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = i; j < std::min(n, 3 * (i / 3) + 6); ++j) {  // blocks (k, k) and (k, k + 1)
        const double v = u(gen) + (i == j ? shift : 0.0);
        B(i, j) = B(j, i) = v, D(i, j) = D(j, i) = v;
      }
    thinfsi::rod::BlockTridiagonal3 T;
    const bool ok = T.factor(B);
    EXPECT_EQ(ok, shift > 1);
    if (!ok) continue;
    Eigen::VectorXd b = Eigen::VectorXd::Random(n), x = b;
    T.solve({x.data(), size_t(n)});
    const Eigen::VectorXd xd = D.fullPivLu().solve(b);
    const double err = (x - xd).norm() / xd.norm();
    std::printf("  block tridiagonal (3x3) LDL^T vs dense: relative difference %.1e\n", err);
    EXPECT_LT(err, 1e-10);
  }
}

void print_report(const char* name, const thinfsi::rod::StepReport& r) {
  std::printf("  %s: %d iterations, threshold %.2e N\n    |R|_inf [N]:", name, r.iterations,
              r.threshold);
  for (double v : r.residuals)
    std::printf(" %.2e", v);
  std::printf("\n    decrement sqrt(R.J^-1 R):");
  for (double v : r.decrements)
    std::printf(" %.2e", v);
  std::printf("\n");
}

// Quadratic convergence, shown on the paper's flexible rod under a 4 atm pressure difference with
// beta = 0.5, gamma = 1, 2 ms into the motion, at dt = 80 us (10 times the coupled step, so that
// Newton needs several iterations). The natural norm of Newton is the decrement
// delta_k = sqrt(R_k . J^-1 R_k) (an energy norm: |R|_inf mixes the very stiff axial and the soft
// bending dofs, 1e7 apart). Quadratic: log(delta_k+1/delta_k) / log(delta_k/delta_k-1) -> 2; the
// test requires >= 1.7 (linear convergence gives 1) for every triple inside the basin (middle
// member below 1e-2 delta_0) whose last member is above the round-off (1e-12 delta_0).
TEST(RodNewton, ConvergesQuadratically) {
  for (double dt : {8e-6, 8e-5}) {
    thinfsi::rod::RodParams p = rodtest::paper_params(50, {0, -0.5}, {0, 0.5});
    p.supports = {{0, true, false, false}, {50, true, false, false}};
    p.newmark = {0.5, 1.0, 1e-12, 25};
    thinfsi::rod::Rod rod(p);
    const int nq = rod.num_quadrature_points();
    std::vector<double> pp(nq, 5 * 101325.0), pm(nq, 101325.0);
    rod.set_face_pressures(pp, pm);
    for (int n = 0; n < int(std::lround(2e-3 / dt)); ++n)
      rod.advance(dt);
    const thinfsi::rod::StepReport& r = rod.advance(dt);
    char name[64];
    std::snprintf(name, sizeof name, "paper rod, step at t = 2 ms, dt = %.0f us", dt * 1e6);
    print_report(name, r);
    const auto& d = r.decrements;
    int checked = 0;
    for (size_t k = 1; k + 1 < d.size(); ++k) {
      if (d[k] > 1e-2 * d[0] || d[k + 1] < 1e-12 * d[0]) continue;
      const double order = std::log(d[k + 1] / d[k]) / std::log(d[k] / d[k - 1]);
      std::printf("    observed order at iteration %zu: %.2f\n", k + 2, order);
      EXPECT_GE(order, 1.7);
      ++checked;
    }
    if (dt > 1e-5) {
      EXPECT_GE(checked, 2);
    }
    EXPECT_LT(r.residuals.back(), r.threshold);
  }
}

TEST(RodNewton, NonConvergenceIsAnErrorAndLeavesTheStateUnchanged) {
  thinfsi::rod::RodParams p = rodtest::paper_params(10);
  p.supports = {{0, true, true, true}};
  p.newmark.max_iter = 1;
  thinfsi::rod::Rod rod(p);
  std::vector<double> f(rod.num_dofs(), 0.0);
  f[3 * 10 + 1] = 100.0;
  rod.set_nodal_forces(f);
  const std::vector<double> before = rod.save_state();
  try {
    rod.advance(0.05);
    FAIL() << "expected thinfsi::rod::ConvergenceError";
  } catch (const thinfsi::rod::ConvergenceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("did not converge"), std::string::npos) << m;
    EXPECT_NE(m.find("max_iter = 1"), std::string::npos) << m;
    EXPECT_NE(m.find("reduce dt"), std::string::npos) << m;
  }
  EXPECT_EQ(rod.save_state(), before);
}

// The paper's flexible case: 50 elements, x restrained at both tips, a 4 atm pressure difference,
// beta = 0.5, gamma = 1, dt = 8 us. Newton must converge in a few iterations at every step.
TEST(RodNewton, PaperFlexibleCaseConvergesInFewIterations) {
  thinfsi::rod::RodParams p = rodtest::paper_params(50, {0, -0.5}, {0, 0.5});
  p.supports = {{0, true, false, false}, {50, true, false, false}};
  p.newmark = {0.5, 1.0, 1e-10, 25};
  thinfsi::rod::Rod rod(p);
  const int nq = rod.num_quadrature_points();
  std::vector<double> pp(nq, 5 * 101325.0), pm(nq, 101325.0);
  int worst = 0;
  for (int n = 0; n < 500; ++n) {
    rod.set_face_pressures(pp, pm);
    worst = std::max(worst, rod.advance(8e-6).iterations);
  }
  const double mid_x = rod.positions()[3 * 25];
  std::printf("  500 steps of 8 us: at most %d Newton iterations per step; midpoint x = %.4f m\n",
              worst, mid_x);
  EXPECT_LE(worst, 4);
  EXPECT_GT(mid_x, 0.0);  // the - face (p = 1 atm) is downstream: n = (-1, 0), force along +x
}

}  // namespace
