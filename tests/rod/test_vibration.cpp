// Small-amplitude vibration against exact beam and bar theory: bending frequencies of a simply
// supported and of a cantilever rod, the axial frequencies and the axial wave speed sqrt(E / rho).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double E = 6e9, rho = 1000, A = 1e-3;
// A slender section, r^2 = I/A = 2.25e-8 m^2, so that the rotary inertia in the mass matrix shifts
// the frequencies by r^2 k^2 / 2 <= 7e-7 (third cantilever mode), far below the errors measured.
constexpr double I = 2.25e-11;

// Lowest frequencies [rad/s] of the linearised rod about its (unstressed) reference state:
// K phi = omega^2 M phi over the free dofs, with K the consistent tangent and M the mass matrix.
// Solved as M phi = mu K phi, mu = 1 / omega^2, so that the lowest frequencies are the largest mu
// and carry round-off relative to themselves (the other way round, the tiny rotary masses would put
// omega_max^2 / omega_1^2 ~ 1e11 in front of eps).
Eigen::VectorXd frequencies(const thinfsi::rod::Rod& rod) {
  const Eigen::MatrixXd K = rod.tangent_dense(), M = rod.mass_dense();
  std::vector<int> free;
  for (int i = 0; i < rod.num_dofs(); ++i)
    if (!rod.is_fixed(i)) free.push_back(i);
  const int n = int(free.size());
  Eigen::MatrixXd Kf(n, n), Mf(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      Kf(i, j) = K(free[i], free[j]), Mf(i, j) = M(free[i], free[j]);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Mf, Kf, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd mu = es.eigenvalues();  // ascending
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i)
    w[i] = 1 / std::sqrt(mu[n - 1 - i]);
  return w;
}

enum class Kind { kBendingSimplySupported, kBendingCantilever, kAxialFixedFree };

thinfsi::rod::Rod make_rod(int ne, Kind kind) {
  thinfsi::rod::RodParams p;
  p.material = {E, rho};
  p.section = {A, I, 1e-3};
  p.nodes = thinfsi::rod::straight_nodes({0, 0}, {1, 0}, ne);
  // Bending: x fixed everywhere (at the linear level bending and stretching decouple; this keeps
  // the axial modes out of the spectrum). Axial: y and theta fixed everywhere.
  for (int a = 0; a <= ne; ++a) {
    thinfsi::rod::Support s{a, kind != Kind::kAxialFixedFree, kind == Kind::kAxialFixedFree,
                            kind == Kind::kAxialFixedFree};
    if (kind == Kind::kBendingSimplySupported && (a == 0 || a == ne)) s.y = true;
    if (kind == Kind::kBendingCantilever && a == 0) s.y = s.theta = true;
    if (kind == Kind::kAxialFixedFree && a == 0) s.x = true;
    p.supports.push_back(s);
  }
  return thinfsi::rod::Rod(p);
}

// Exact values: simply supported Rayleigh beam (Euler-Bernoulli plus the rotary inertia the mass
// matrix carries), omega^2 = EI k^4 / (rho A (1 + r^2 k^2)), k = n pi / L; cantilever
// Euler-Bernoulli, omega = (beta_n L)^2 sqrt(EI / rho A) / L^2; fixed-free bar,
// omega = (2n - 1) pi c / (2 L), c = sqrt(E / rho).
double exact(Kind kind, int n) {
  const double ei_ra = E * I / (rho * A);
  switch (kind) {
    case Kind::kBendingSimplySupported: {
      const double k = n * kPi;
      return std::sqrt(ei_ra * std::pow(k, 4) / (1 + I / A * k * k));
    }
    case Kind::kBendingCantilever: {
      const double bl[] = {1.8751040687119611, 4.6940911329741746, 7.8547574382376126};
      return bl[n - 1] * bl[n - 1] * std::sqrt(ei_ra);
    }
    case Kind::kAxialFixedFree:
      return (2 * n - 1) * kPi * std::sqrt(E / rho) / 2;
  }
  return 0;
}

// Frequencies of modes 1 to 3 on 4 .. 64 elements. The translational mass is that of linear
// interpolation while the stiffness is Hermite-cubic, so the error is O(h^2): required are errors
// falling at every refinement, an observed order in [1.8, 2.2] between the two finest meshes, and
// a relative error below 2.5e-3 for modes 1 to 3 at 64 elements (the measured leading term is
// about (k h)^2 / 12, k the wave number: 1.8e-3 for the third simply supported mode).
void check_convergence(Kind kind, const char* name) {
  const int meshes[] = {4, 8, 16, 32, 64};
  double err[5][3];
  std::printf("  %s: relative frequency error, modes 1..3\n", name);
  for (int m = 0; m < 5; ++m) {
    const Eigen::VectorXd w = frequencies(make_rod(meshes[m], kind));
    std::printf("    %2d elements:", meshes[m]);
    for (int n = 1; n <= 3; ++n) {
      err[m][n - 1] = std::abs(w[n - 1] / exact(kind, n) - 1);
      std::printf("  %.3e", err[m][n - 1]);
    }
    std::printf("\n");
  }
  for (int n = 0; n < 3; ++n) {
    for (int m = 1; m < 5; ++m)
      EXPECT_LT(err[m][n], err[m - 1][n]) << name << " mode " << n + 1;
    const double order = std::log2(err[3][n] / err[4][n]);
    std::printf("    mode %d: observed order %.2f\n", n + 1, order);
    EXPECT_GT(order, 1.8) << name;
    EXPECT_LT(order, 2.2) << name;
    EXPECT_LT(err[4][n], 2.5e-3) << name;
  }
}

TEST(RodVibration, SimplySupportedBendingFrequenciesConverge) {
  check_convergence(Kind::kBendingSimplySupported, "simply supported");
}

TEST(RodVibration, CantileverBendingFrequenciesConverge) {
  check_convergence(Kind::kBendingCantilever, "cantilever");
}

TEST(RodVibration, AxialFrequenciesGiveTheBarWaveSpeed) {
  check_convergence(Kind::kAxialFixedFree, "axial, fixed-free");
  const Eigen::VectorXd w = frequencies(make_rod(64, Kind::kAxialFixedFree));
  std::printf("    wave speed from mode 1, 64 elements: %.3f m/s (sqrt(E/rho) = %.3f m/s)\n",
              2 * w[0] / kPi, std::sqrt(E / rho));
}

// Time domain: a right-going Gaussian pulse, u = U0 exp(-((X - 0.3)/sigma)^2), v = -c du/dX, on a
// free bar of 400 elements (y and theta fixed), sigma = 0.05 m = 20 elements, trapezoidal rule with
// dt = h / (2 c). The centroid of the kinetic energy must travel at c = sqrt(E / rho): over
// 0.4 m the expected errors are the dispersion of the mesh, ~(h / sigma)^2 / 8 ~ 3e-4, the time
// step's (omega dt)^2 / 12 ~ 1e-5 and the strain's nonlinearity ~ U0 / sigma = 2e-4. Tolerance
// 2e-3.
TEST(RodVibration, AxialWaveTravelsAtBarSpeed) {
  const int ne = 400;
  const double c = std::sqrt(E / rho), sigma = 0.05, U0 = 1e-5, h = 1.0 / ne;
  thinfsi::rod::RodParams p;
  p.material = {E, rho};
  p.section = {A, I, 1e-3};
  p.nodes = thinfsi::rod::straight_nodes({0, 0}, {1, 0}, ne);
  for (int a = 0; a <= ne; ++a)
    p.supports.push_back({a, false, true, true});
  thinfsi::rod::Rod rod(p);
  std::vector<double> x(rod.positions().begin(), rod.positions().end()), v(x.size(), 0.0);
  for (int a = 0; a <= ne; ++a) {
    const double X = a * h, s = (X - 0.3) / sigma, u = U0 * std::exp(-s * s);
    x[3 * a] = X + u;
    v[3 * a] = -c * (-2 * s / sigma) * u;
  }
  rod.set_state(x, v);
  rod.initialize_acceleration();
  auto centroid = [&rod, ne, h] {
    double s = 0, w = 0;
    for (int a = 0; a <= ne; ++a) {
      const double k = rod.velocities()[3 * a] * rod.velocities()[3 * a];
      s += k * a * h, w += k;
    }
    return s / w;
  };
  const double dt = h / (2 * c), x0 = centroid();
  const int steps = int(std::lround(0.4 / c / dt));
  for (int n = 0; n < steps; ++n)
    rod.advance(dt);
  const double speed = (centroid() - x0) / rod.time();
  std::printf(
      "  pulse centroid %.4f m -> %.4f m in %.3e s: speed %.3f m/s, sqrt(E/rho) = %.3f m/s, "
      "relative error %.2e\n",
      x0, centroid(), rod.time(), speed, c, speed / c - 1);
  EXPECT_NEAR(speed / c, 1.0, 2e-3);
}

}  // namespace
