// What the rod reports to the fluid: its deformed centerline as points, the velocity at each, and
// its thickness h_s (the fluid-facing surface is the set at distance h_s/2 from the centerline).
#pragma once

#include <span>
#include <vector>

#include "rod/loads.hpp"

namespace thinfsi::rod {

struct InterfaceGeometry {
  std::vector<Vec2> points;      // from node 0 to node N along the centerline
  std::vector<Vec2> velocities;  // velocity of each point
  double thickness = 0;
};

// Nodes, and (with midpoints) the Hermite-curve point at xi = 1/2 of each element between them:
// x_m = (x1 + x2)/2 + (l/8)(t1 - t2) n. Its velocity is the exact time derivative,
// v_m = (v1 + v2)/2 + (1/8)[(l' (t1 - t2) + l (w1 - w2)) n - l (t1 - t2) beta' e],
// with l' = e . (v2 - v1), beta' = n . (v2 - v1) / l and w_a the nodal angular velocities.
InterfaceGeometry interface_geometry(std::span<const ElementRef> elements,
                                     std::span<const double> q, std::span<const double> v,
                                     double thickness, bool midpoints);

}  // namespace thinfsi::rod