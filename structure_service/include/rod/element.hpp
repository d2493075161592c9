// The co-rotational rod element (docs/method.md section 2): energy, internal force, consistent
// tangent.
//
// An element joins nodes a = 1, 2 with dofs q = (x1, y1, theta1, x2, y2, theta2). In its reference
// configuration it is straight, of length L, along the unit chord (c0, s0). Currently its chord
// d = (x2 - x1, y2 - y1) has length l = |d| and has turned by beta from the reference chord; the
// local end rotations are t_a = theta_a - beta. The strain energy is
//
//   U_e = E A [ L - l + l ln(l/L) ] + (2 E I / l) (t1^2 + t1 t2 + t2^2),
//
// the membrane part from W(lambda) = E (1 - lambda + lambda ln lambda) (nominal stress linear in
// the logarithmic strain, axial force N = E A ln(l/L)), the bending part from the Hermite cubic w
// with w'(0) = t1, w'(l) = t2 integrated over the current chord. Force and tangent follow by the
// chain rule through s = (l, t1, t2): F = J^T dU/ds, K = J^T H J + U_l d2l/dq2 - (U_t1 + U_t2)
// d2beta/dq2, with J = ds/dq and H = d2U/ds2 (docs/rod.md derives each term).
#pragma once

#include <Eigen/Core>

namespace thinfsi::rod {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Reference data of one element: its stiffnesses and straight reference chord.
struct ElementRef {
  double EA = 0;  // membrane stiffness E A
  double EI = 0;  // bending stiffness E I
  double L = 0;   // reference length
  double c0 = 1;  // reference chord direction (cos, sin)
  double s0 = 0;
};

// Current kinematics of one element, computed from its dofs.
struct ElementKinematics {
  double l = 0;           // current chord length
  double ex = 1, ey = 0;  // unit chord e = d / l
  double beta = 0;        // chord rotation from the reference chord
  double t1 = 0, t2 = 0;  // local end rotations t_a = theta_a - beta
};

// Chord rotation beta: the angle from the reference chord to d, in (-pi, pi] from atan2 of the
// cross and dot products, then shifted by a multiple of 2 pi to lie within pi of (theta1 +
// theta2)/2. The cross-section rotations carry the winding number, so beta is continuous through
// any number of turns without history, as long as the element's local rotations stay below pi (a
// bending distortion of 180 degrees over one element is far outside the element's range of validity
// anyway).
ElementKinematics element_kinematics(const ElementRef& ref, const Vec6& q);

struct ElementEnergy {
  double membrane = 0;  // E A [L - l + l ln(l/L)]
  double bending = 0;   // (2 E I / l)(t1^2 + t1 t2 + t2^2)
};

ElementEnergy element_energy(const ElementRef& ref, const Vec6& q);

// Internal force F = dU_e/dq. Returns the kinematics it used.
ElementKinematics element_force(const ElementRef& ref, const Vec6& q, Vec6& f);

// Internal force and consistent tangent K = d2U_e/dq2 (symmetric).
ElementKinematics element_force_tangent(const ElementRef& ref, const Vec6& q, Vec6& f, Mat6& K);

}  // namespace thinfsi::rod