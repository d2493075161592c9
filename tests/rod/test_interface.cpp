// The pressure load of eq. (21), the quadrature points, the interface reported to the fluid,
// supports, checkpoint/restart, and the errors on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rod/rod.hpp"
#include "rod_test_util.hpp"

namespace {

// The rod bent into a smooth, stretched, rotated shape with sections turned along with it.
std::vector<double> bent_state(const thinfsi::rod::Rod& rod) {
  std::vector<double> x(rod.positions().begin(), rod.positions().end());
  for (int a = 0; a < rod.num_nodes(); ++a) {
    const double s = double(a) / rod.num_elements(), ang = 0.4 + 1.2 * s;
    x[3 * a] = 0.2 + 1.01 * std::sin(ang) / 1.2;
    x[3 * a + 1] = -0.1 - 1.01 * std::cos(ang) / 1.2;
    x[3 * a + 2] = 1.2 * s + 0.05 * std::sin(7 * s);  // the chord turns by 1.2 s on average
  }
  return x;
}

// A uniform pressure difference dp = p_minus - p_plus: eq. (21) must give the total force
// dp rot90(x_N - x_0) (n ds = rot90(dx), and 2-point Gauss integrates the Hermite curve's tangent
// exactly), on a straight rod along any direction and on a bent one. On a straight rod the end
// moments are the classical -/+ dp h^2 / 12 and the interior ones cancel.
TEST(RodLoads, UniformPressureGivesExactResultant) {
  thinfsi::rod::RodParams p = rodtest::paper_params(10, {0.1, 0.2}, {0.7, 1.0});
  thinfsi::rod::Rod rod(p);
  const double dp = 4e5;
  std::vector<double> pp(rod.num_quadrature_points(), 5e5), pm(rod.num_quadrature_points(), 9e5);
  rod.set_face_pressures(pp, pm);
  for (int bent = 0; bent < 2; ++bent) {
    if (bent) {
      std::vector<double> v(rod.num_dofs(), 0.0);
      rod.set_state(bent_state(rod), v);
    }
    const Eigen::VectorXd f = rod.external_force();
    double fx = 0, fy = 0;
    for (int a = 0; a < rod.num_nodes(); ++a)
      fx += f[3 * a], fy += f[3 * a + 1];
    const auto x = rod.positions();
    const double dx = x[3 * 10] - x[0], dy = x[3 * 10 + 1] - x[1];
    const double ex = -dp * dy, ey = dp * dx;  // dp rot90(x_N - x_0)
    const double err = std::hypot(fx - ex, fy - ey) / std::hypot(ex, ey);
    std::printf("  %s rod: resultant (%.6e, %.6e) N, exact (%.6e, %.6e) N, relative error %.1e\n",
                bent ? "bent" : "straight", fx, fy, ex, ey, err);
    EXPECT_LT(err, 1e-13);
    if (!bent) {
      const double h = 0.1;  // element length: |(0.6, 0.8)| / 6 ... = 1 / 10
      EXPECT_NEAR(f[2], dp * h * h / 12, 1e-9 * dp * h * h);
      EXPECT_NEAR(f[3 * 10 + 2], -dp * h * h / 12, 1e-9 * dp * h * h);
      EXPECT_NEAR(f[3 * 5 + 2], 0.0, 1e-9 * dp * h * h);
    }
  }
}

TEST(RodLoads, QuadraturePointsLieOnTheCenterlineWithUnitNormals) {
  thinfsi::rod::RodParams p = rodtest::paper_params(8);
  p.quadrature_points_per_element = 3;
  thinfsi::rod::Rod rod(p);
  auto q = rod.quadrature_points();
  ASSERT_EQ(int(q.size()), 24);
  double w = 0;
  for (const auto& pt : q) {
    EXPECT_NEAR(pt.n.x, 0.0, 1e-15);  // straight along +x: n = (0, 1)
    EXPECT_NEAR(pt.n.y, 1.0, 1e-15);
    EXPECT_NEAR(pt.x.x, (pt.element + pt.xi) / 8, 1e-15);
    w += pt.weight;
  }
  EXPECT_NEAR(w, 1.0, 1e-14);
  std::vector<double> v(rod.num_dofs(), 0.0);
  rod.set_state(bent_state(rod), v);
  for (const auto& pt : rod.quadrature_points())
    EXPECT_NEAR(std::hypot(pt.n.x, pt.n.y), 1, 1e-14);
}

// The interface: nodes and Hermite midpoints in order; the midpoint velocity must be the time
// derivative of the midpoint position (central difference along x + t v, step 1e-6 s: error
// ~1e-10).
TEST(RodInterface, MidpointVelocityIsTheRateOfTheHermiteMidpoint) {
  thinfsi::rod::RodParams p = rodtest::paper_params(6);
  thinfsi::rod::Rod rod(p);
  const std::vector<double> x = bent_state(rod);
  std::vector<double> v(rod.num_dofs());
  for (int i = 0; i < rod.num_dofs(); ++i)
    v[i] = std::sin(1.0 + 0.7 * i);
  rod.set_state(x, v);
  const thinfsi::rod::InterfaceGeometry g = rod.interface();
  ASSERT_EQ(g.points.size(), 13u);
  EXPECT_EQ(g.thickness, 3e-3);
  const double h = 1e-6;
  auto shifted = [&](double t) {
    std::vector<double> xs(x);
    for (size_t i = 0; i < xs.size(); ++i)
      xs[i] += t * v[i];
    thinfsi::rod::Rod r2(p);
    r2.set_state(xs, v);
    return r2.interface().points;
  };
  const auto plus = shifted(h), minus = shifted(-h);
  double worst = 0;
  for (size_t i = 0; i < g.points.size(); ++i) {
    const double fx = (plus[i].x - minus[i].x) / (2 * h), fy = (plus[i].y - minus[i].y) / (2 * h);
    worst = std::max(worst, std::hypot(fx - g.velocities[i].x, fy - g.velocities[i].y));
  }
  std::printf("  interface velocity vs finite difference of positions: max error %.1e m/s\n",
              worst);
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(g.points[0].x, x[0]);
  EXPECT_EQ(g.points[12].y, x[3 * 6 + 1]);
}

TEST(RodInterface, MaxSpeedOfARigidTranslation) {
  thinfsi::rod::Rod rod(rodtest::paper_params(4));
  std::vector<double> x(rod.positions().begin(), rod.positions().end()), v(rod.num_dofs(), 0.0);
  for (int a = 0; a < rod.num_nodes(); ++a)
    v[3 * a] = 3, v[3 * a + 1] = 4;
  rod.set_state(x, v);
  EXPECT_NEAR(rod.max_interface_speed(), 5.0, 1e-14);
}

TEST(RodSupports, RestrainedDofsStayPut) {
  thinfsi::rod::RodParams p = rodtest::paper_params(50, {0, -0.5}, {0, 0.5});
  p.supports = {{0, true, false, false}, {50, true, false, false}};
  p.newmark = {0.5, 1.0, 1e-10, 25};
  thinfsi::rod::Rod rod(p);
  std::vector<double> pp(rod.num_quadrature_points(), 5e5), pm(rod.num_quadrature_points(), 1e5);
  rod.set_face_pressures(pp, pm);
  for (int n = 0; n < 100; ++n)
    rod.advance(8e-6);
  EXPECT_EQ(rod.positions()[0], 0.0);
  EXPECT_EQ(rod.positions()[3 * 50], 0.0);
  EXPECT_EQ(rod.velocities()[0], 0.0);
  EXPECT_GT(rod.positions()[3 * 25], 1e-4);  // the middle has moved downstream
}

// Checkpoint/restart: restoring a saved state makes the following steps bitwise identical.
TEST(RodCheckpoint, RestartIsBitwise) {
  thinfsi::rod::RodParams p = rodtest::paper_params(50, {0, -0.5}, {0, 0.5});
  p.supports = {{0, true, false, false}, {50, true, false, false}};
  p.newmark = {0.5, 1.0, 1e-10, 25};
  thinfsi::rod::Rod a(p), b(p);
  std::vector<double> pp(a.num_quadrature_points()), pm(a.num_quadrature_points(), 1e5);
  for (int n = 0; n < 50; ++n) {
    for (size_t i = 0; i < pp.size(); ++i)
      pp[i] = 5e5 * (1 + 0.1 * std::sin(0.01 * n + 0.1 * double(i)));
    a.set_face_pressures(pp, pm);
    a.advance(8e-6);
  }
  const std::vector<double> saved = a.save_state();
  for (int n = 0; n < 50; ++n)
    a.advance(8e-6);
  b.restore_state(saved);
  for (int n = 0; n < 50; ++n)
    b.advance(8e-6);
  EXPECT_EQ(a.save_state(), b.save_state());
}

TEST(RodErrors, BadInputSaysWhatAndHow) {
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const thinfsi::rod::Error& e) {
      return e.what();
    }
    return "";
  };
  thinfsi::rod::RodParams p = rodtest::paper_params(4);
  p.material.E = -1;
  EXPECT_NE(message([&] { thinfsi::rod::Rod r(p); }).find("material E = -1 Pa must be > 0"),
            std::string::npos);
  p = rodtest::paper_params(4);
  p.newmark.beta = 0.7;
  EXPECT_NE(message([&] { thinfsi::rod::Rod r(p); }).find("beta = 0.7 must lie in (0, 0.5]"),
            std::string::npos);
  p = rodtest::paper_params(4);
  p.nodes[2] = p.nodes[1];
  EXPECT_NE(message([&] { thinfsi::rod::Rod r(p); }).find("nodes 1 and 2 coincide"),
            std::string::npos);
  p = rodtest::paper_params(4);
  p.supports = {{7, true, false, false}};
  EXPECT_NE(message([&] { thinfsi::rod::Rod r(p); }).find("support at node 7 is outside"),
            std::string::npos);
  thinfsi::rod::Rod r(rodtest::paper_params(4));
  std::vector<double> three(3, 0.0);
  EXPECT_NE(message([&] { r.set_face_pressures(three, three); }).find("(8), got 3 and 3"),
            std::string::npos);
  EXPECT_NE(message([&] { r.advance(-1); }).find("must be finite and > 0"), std::string::npos);
}

}  // namespace
