#include "ghost/interface.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace thinfsi::ghost {

Vec2 Rod::tangent(std::size_t k) const {
  const Vec2 d = points[k + 1] - points[k];
  return (1.0 / norm(d)) * d;
}

Vec2 Rod::velocity_at(std::size_t k, double s) const {
  if (velocity.empty()) return {};
  return velocity[k] + s * (velocity[k + 1] - velocity[k]);
}

double Rod::max_speed() const {
  double m = 0;
  for (const Vec2& v : velocity)
    m = std::max(m, norm(v));
  return m;
}

void Rod::check() const {
  if (points.size() < 2)
    throw std::invalid_argument("rod: needs at least 2 centerline points, got " +
                                std::to_string(points.size()) + "; give node 0 to node N");
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    if (!(norm(points[k + 1] - points[k]) > 0))
      throw std::invalid_argument("rod: segment " + std::to_string(k) +
                                  " has zero length; remove the repeated point");
  if (!velocity.empty() && velocity.size() != points.size())
    throw std::invalid_argument("rod: " + std::to_string(velocity.size()) + " velocities for " +
                                std::to_string(points.size()) +
                                " points; give one per point or none (at rest)");
  if (!(thickness >= 0))
    throw std::invalid_argument("rod: thickness " + std::to_string(thickness) + " must be >= 0");
}

Rod translated(const Rod& rod, Vec2 d) {
  Rod r = rod;
  for (Vec2& p : r.points)
    p = p + d;
  return r;
}

}  // namespace thinfsi::ghost