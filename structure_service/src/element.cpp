// Co-rotational rod element: see element.hpp for the energy and docs/rod.md for the derivation.
#include "rod/element.hpp"

#include <cmath>
#include <numbers>

namespace thinfsi::rod {

ElementKinematics element_kinematics(const ElementRef& ref, const Vec6& q) {
  ElementKinematics k;
  const double dx = q[3] - q[0], dy = q[4] - q[1];
  k.l = std::sqrt(dx * dx + dy * dy);
  k.ex = dx / k.l;
  k.ey = dy / k.l;
  // beta in (-pi, pi] from the reference chord, then the branch nearest the mean section rotation.
  const double raw = std::atan2(ref.c0 * dy - ref.s0 * dx, ref.c0 * dx + ref.s0 * dy);
  const double two_pi = 2 * std::numbers::pi;
  const double theta_mean = 0.5 * (q[2] + q[5]);
  k.beta = raw + two_pi * std::round((theta_mean - raw) / two_pi);
  k.t1 = q[2] - k.beta;
  k.t2 = q[5] - k.beta;
  return k;
}

ElementEnergy element_energy(const ElementRef& ref, const Vec6& q) {
  const ElementKinematics k = element_kinematics(ref, q);
  return {ref.EA * (ref.L - k.l + k.l * std::log(k.l / ref.L)),
          2 * ref.EI / k.l * (k.t1 * k.t1 + k.t1 * k.t2 + k.t2 * k.t2)};
}

namespace {

// Derivatives of U_e with respect to s = (l, t1, t2).
struct Generalised {
  double Ul;      // dU/dl = E A ln(l/L) - (2 E I / l^2) Q  (axial force, membrane + bending part)
  double M1, M2;  // dU/dt_a: end moments (2 E I / l)(2 t1 + t2), (2 E I / l)(t1 + 2 t2)
  double c;       // 2 E I / l
  double Q;       // t1^2 + t1 t2 + t2^2
};

Generalised generalised(const ElementRef& ref, const ElementKinematics& k) {
  Generalised g;
  g.c = 2 * ref.EI / k.l;
  g.Q = k.t1 * k.t1 + k.t1 * k.t2 + k.t2 * k.t2;
  g.Ul = ref.EA * std::log(k.l / ref.L) - g.c * g.Q / k.l;
  g.M1 = g.c * (2 * k.t1 + k.t2);
  g.M2 = g.c * (k.t1 + 2 * k.t2);
  return g;
}

// F = Ul r + M1 (e3 - z) + M2 (e6 - z), with r = dl/dq = (-e, 0, e, 0) and
// z = dbeta/dq = (-n, 0, n, 0) / l, n = (-ey, ex) the chord normal.
void assemble_force(const ElementKinematics& k, const Generalised& g, Vec6& f) {
  const double zx = k.ey / k.l, zy = -k.ex / k.l;  // -n / l
  const double Mt = g.M1 + g.M2;
  f[0] = -g.Ul * k.ex - Mt * zx;
  f[1] = -g.Ul * k.ey - Mt * zy;
  f[2] = g.M1;
  f[3] = g.Ul * k.ex + Mt * zx;
  f[4] = g.Ul * k.ey + Mt * zy;
  f[5] = g.M2;
}

}  // namespace

ElementKinematics element_force(const ElementRef& ref, const Vec6& q, Vec6& f) {
  const ElementKinematics k = element_kinematics(ref, q);
  assemble_force(k, generalised(ref, k), f);
  return k;
}

ElementKinematics element_force_tangent(const ElementRef& ref, const Vec6& q, Vec6& f, Mat6& K) {
  const ElementKinematics k = element_kinematics(ref, q);
  const Generalised g = generalised(ref, k);
  assemble_force(k, g, f);

  // J = ds/dq, rows r = dl/dq, g1 = dt1/dq = e3 - z, g2 = dt2/dq = e6 - z.
  const double zx = -k.ey / k.l, zy = k.ex / k.l;  // n / l: z = (-zx, -zy, 0, zx, zy, 0)
  Eigen::Matrix<double, 3, 6> J;
  J << -k.ex, -k.ey, 0, k.ex, k.ey, 0,  //
      zx, zy, 1, -zx, -zy, 0,           //
      zx, zy, 0, -zx, -zy, 1;
  // H = d2U/ds2.
  Eigen::Matrix3d H;
  const double Hll = ref.EA / k.l + 2 * g.c * g.Q / (k.l * k.l);
  H << Hll, -g.M1 / k.l, -g.M2 / k.l,  //
      -g.M1 / k.l, 2 * g.c, g.c,       //
      -g.M2 / k.l, g.c, 2 * g.c;
  K.noalias() = J.transpose() * H * J;

  // Geometric part: Ul d2l/dq2 - (M1 + M2) d2beta/dq2, both of the form B^T S B with B q = d:
  // d2l/dd2 = n n^T / l, d2beta/dd2 = -(e n^T + n e^T) / l^2.
  const double nx = -k.ey, ny = k.ex;
  const double a = g.Ul / k.l, b = (g.M1 + g.M2) / (k.l * k.l);
  const double Sxx = a * nx * nx + b * 2 * k.ex * nx;
  const double Syy = a * ny * ny + b * 2 * k.ey * ny;
  const double Sxy = a * nx * ny + b * (k.ex * ny + k.ey * nx);
  const double S[2][2] = {{Sxx, Sxy}, {Sxy, Syy}};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      K(i, j) += S[i][j];
      K(3 + i, 3 + j) += S[i][j];
      K(i, 3 + j) -= S[i][j];
      K(3 + i, j) -= S[i][j];
    }
  }
  return k;
}

}  // namespace thinfsi::rod