// Where the rod meets the fluid: its deformed centerline (the Hermite curve of each element), the
// quadrature points at which it wants the two face pressures, and the consistent nodal forces of
// the pressure load, paper eq. (21):
//
//   F_ext,ia = integral over the rod of (p_minus - p_plus) n_i N_a ds,
//
// n the rod's positive normal (the tangent, oriented from node 0 to node N, turned by +90 degrees),
// p_plus the pressure on the side n points to. Docs: docs/rod.md, "External load".
#pragma once

#include <span>
#include <vector>

#include "rod/element.hpp"

namespace thinfsi::rod {

struct Vec2 {
  double x = 0, y = 0;
};

// Gauss-Legendre rule on [0, 1] with 1 to 4 points.
struct GaussRule {
  int n = 0;
  double xi[4] = {};
  double w[4] = {};
};
GaussRule gauss_rule(int points);

// The element's centerline in the co-rotational frame: x(xi) = x1 + xi l e + w(xi) n, with the
// Hermite cubic w(xi) = l (H2(xi) t1 + H4(xi) t2), H2 = xi (1 - xi)^2, H4 = xi^2 (xi - 1), which
// has slope t1 at node 1 and t2 at node 2 relative to the chord. dx_dxi is the derivative in xi.
struct CurvePoint {
  Vec2 x, dx_dxi;
};
CurvePoint centerline_point(const ElementKinematics& k, const Vec6& q, double xi);

// A point at which the rod asks for the face pressures.
struct QuadraturePoint {
  Vec2 x;             // position on the deformed centerline
  Vec2 n;             // unit positive normal of the centerline there
  double weight = 0;  // arclength it stands for (the weights of the rod sum to its length)
  int element = 0;    // element it belongs to
  double xi = 0;      // its coordinate in [0, 1] along that element
};

// Nodal forces of eq. (21) from the pressure difference dp = p_minus - p_plus at the rule's points
// of one element, added into f (6 dofs). The traction dp n ds = dp rot90(dx/dxi) dxi splits into a
// transverse part (chord normal), distributed with the Hermite functions H1, l H2, H3, l H4 (forces
// and end moments), and an axial part (chord direction), distributed with the linear 1 - xi, xi.
void add_pressure_forces(const ElementKinematics& k, const GaussRule& rule,
                         std::span<const double> dp, Vec6& f);

}  // namespace thinfsi::rod