// The element's force and tangent against finite differences of its energy and force, and the
// invariance of the element and of the whole rod under rigid-body motions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/element.hpp"
#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

using thinfsi::rod::ElementRef;
using thinfsi::rod::Mat6;
using thinfsi::rod::Vec6;

constexpr double kPi = std::numbers::pi;

// The paper's section (E = 6e9 Pa, A = 1e-3 m^2, I = 2.25e-9 m^4) on a 0.1 m element whose
// reference chord is at 35 degrees, so no test relies on the reference being along x.
ElementRef reference_element() {
  const double phi = 35 * kPi / 180;
  return {6e9 * 1e-3, 6e9 * 2.25e-9, 0.1, std::cos(phi), std::sin(phi)};
}

// The same element with E A lowered to 100 E I / L^2, so that the bending terms weigh as much as
// the membrane terms in the norms below (with the paper's section E A L^2 / E I = 4.4e3 would hide
// a bending error below the finite-difference noise).
ElementRef balanced_element() {
  ElementRef r = reference_element();
  r.EA = 100 * r.EI / (r.L * r.L);
  return r;
}

// Dofs of the element stretched by `stretch`, turned rigidly by `rot` about node 1 and then given
// local end rotations t1, t2 (theta_a = rot + t_a).
Vec6 deformed(const ElementRef& r, double stretch, double rot, double t1, double t2) {
  const double l = r.L * stretch;
  const double c = std::cos(rot) * r.c0 - std::sin(rot) * r.s0;
  const double s = std::sin(rot) * r.c0 + std::cos(rot) * r.s0;
  Vec6 q;
  q << 0.3, -0.2, rot + t1, 0.3 + l * c, -0.2 + l * s, rot + t2;
  return q;
}

double energy(const ElementRef& r, const Vec6& q) {
  const auto e = thinfsi::rod::element_energy(r, q);
  return e.membrane + e.bending;
}

struct Case {
  const char* name;
  double stretch, rot, t1, t2;
};

// Stretched, compressed, rotated (past 90 and 180 degrees and past a full turn) and bent elements.
const Case kCases[] = {
    {"stretched", 1.01, 0.0, 0.0, 0.0},
    {"compressed", 0.95, 0.0, 0.0, 0.0},
    {"rotated_30", 1.002, kPi / 6, 0.0, 0.0},
    {"bent", 1.0, 0.0, 0.1, -0.05},
    {"bent_antisym", 1.001, 0.0, 0.08, 0.08},
    {"rotated_120_bent", 1.003, 2 * kPi / 3, 0.05, 0.12},
    {"rotated_200_bent", 0.998, 200 * kPi / 180, -0.1, 0.04},
    {"rotated_minus_100", 0.97, -100 * kPi / 180, 0.02, -0.15},
    {"rotated_400_bent", 1.004, 400 * kPi / 180, 0.07, -0.03},
};

// Central differences: F from U with step h (truncation h^2 U''' ~ 1e-8 relative here, round-off
// eps U / h ~ 1e-9), K from F with the same step. The tolerance 1e-6 leaves two decades of margin
// above both and is far below any formula error (a wrong term is an O(1) relative error).
TEST(RodElement, ForceAndTangentMatchFiniteDifferences) {
  for (const ElementRef& r : {reference_element(), balanced_element()}) {
    std::printf("  E A L^2 / E I = %.0f\n", r.EA * r.L * r.L / r.EI);
    const double h = 1e-6;
    for (const Case& c : kCases) {
      const Vec6 q = deformed(r, c.stretch, c.rot, c.t1, c.t2);
      Vec6 f, f2;
      Mat6 K, K2;
      thinfsi::rod::element_force_tangent(r, q, f, K);
      thinfsi::rod::element_force(r, q, f2);
      EXPECT_EQ((f - f2).norm(), 0.0) << c.name;
      Vec6 f_fd;
      Mat6 K_fd;
      for (int j = 0; j < 6; ++j) {
        Vec6 qp = q, qm = q;
        qp[j] += h, qm[j] -= h;
        f_fd[j] = (energy(r, qp) - energy(r, qm)) / (2 * h);
        Vec6 fp, fm;
        thinfsi::rod::element_force(r, qp, fp);
        thinfsi::rod::element_force(r, qm, fm);
        K_fd.col(j) = (fp - fm) / (2 * h);
      }
      const double ef = (f - f_fd).norm() / f.norm();
      const double eK = (K - K_fd).norm() / K.norm();
      std::printf("  %-20s |F - F_fd|/|F| = %.2e   |K - K_fd|/|K| = %.2e\n", c.name, ef, eK);
      EXPECT_LT(ef, 1e-6) << c.name;
      EXPECT_LT(eK, 1e-6) << c.name;
      EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm()) << c.name;
    }
  }
}

TEST(RodElement, LocalRotationsAreIndependentOfTheWindingNumber) {
  const ElementRef r = reference_element();
  for (double rot : {0.0, 1.0, 3.0, -3.0, 3.5, 7.0, -20.0, 50.0}) {
    const auto k = thinfsi::rod::element_kinematics(r, deformed(r, 1.0, rot, 0.1, -0.2));
    EXPECT_NEAR(k.beta, rot, 1e-12) << rot;
    EXPECT_NEAR(k.t1, 0.1, 1e-12) << rot;
    EXPECT_NEAR(k.t2, -0.2, 1e-12) << rot;
  }
}

TEST(RodElement, RigidMotionHasNoEnergyAndNoForce) {
  const ElementRef r = reference_element();
  for (double rot : {0.0, 0.4, kPi / 2 + 0.3, kPi, 3.5, -2.9, 7.0, 20.0}) {
    Vec6 q = deformed(r, 1.0, rot, 0.0, 0.0), f;
    thinfsi::rod::element_force(r, q, f);
    // Round-off: l carries a relative error of a few eps, so N = EA ln(l/L) ~ 1e-15 EA.
    EXPECT_LT(std::abs(energy(r, q)), 1e-12 * r.EA * r.L) << rot;
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-12 * r.EA) << rot;
  }
}

// A polyline rod (a quarter circle of 20 chords), moved rigidly by any angle: every node turns its
// section by the same angle. Forces must vanish to round-off: tolerance 1e-10 E A, i.e. a strain of
// 1e-10, four decades above the round-off of l (eps |x| / L ~ 1e-14) and far below any real strain.
TEST(RodAssembly, RigidRotationOfTheWholeRodLeavesItForceFree) {
  thinfsi::rod::RodParams p;
  p.material = {6e9, 1000};
  p.section = {1e-3, 2.25e-9, 3e-3};
  for (int i = 0; i <= 20; ++i) {
    const double s = 0.5 * kPi * i / 20;
    p.nodes.push_back({std::cos(s), std::sin(s)});
  }
  thinfsi::rod::Rod rod(p);
  const double EA = 6e6;
  std::vector<double> x(rod.num_dofs()), v(rod.num_dofs(), 0.0);
  for (double phi : {0.3, kPi / 2 + 0.2, kPi, 3.7, -2.5, 2 * kPi + 1.0, 25.0}) {
    for (int a = 0; a < rod.num_nodes(); ++a) {
      const thinfsi::rod::Vec2 X = p.nodes[a];
      x[3 * a] = 2.0 + std::cos(phi) * X.x - std::sin(phi) * X.y;
      x[3 * a + 1] = -1.0 + std::sin(phi) * X.x + std::cos(phi) * X.y;
      x[3 * a + 2] = phi;
    }
    rod.set_state(x, v);
    const double fmax = rodtest::max_abs(rod.internal_force());
    const double u = rod.membrane_energy() + rod.bending_energy();
    std::printf("  rigid rotation %7.3f rad: max|F_int| = %.2e N (= %.1e E A), U = %.1e J\n", phi,
                fmax, fmax / EA, u);
    EXPECT_LT(fmax, 1e-10 * EA) << phi;
    EXPECT_LT(std::abs(u), 1e-12 * EA) << phi;
  }
}

}  // namespace
