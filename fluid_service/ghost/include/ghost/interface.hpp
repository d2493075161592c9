// What the rod gives the fluid (docs/method.md 3): its centerline as a polyline from node 0 to
// node N, the velocity of each node, and its thickness h_s. The same data the structure solver
// reports, so the ghost fluid method runs with a rigid or prescribed-motion rod as well.
//
// Positive normal of a segment: its tangent (from node k towards node k+1) rotated by +90 degrees,
// n = (-t_y, t_x). The + side is where n points.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace thinfsi::ghost {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::sqrt(a.x * a.x + a.y * a.y);
}
// rotation by +90 degrees
inline Vec2 perp(Vec2 a) {
  return {-a.y, a.x};
}

struct Rod {
  std::vector<Vec2> points;    // centerline nodes 0..N (N >= 1)
  std::vector<Vec2> velocity;  // one per node; empty means at rest
  double thickness = 0;        // h_s >= 0; the fluid sees the set at distance h_s / 2

  std::size_t segments() const { return points.empty() ? 0 : points.size() - 1; }
  Vec2 tangent(std::size_t k) const;  // unit, node k -> k + 1
  Vec2 normal(std::size_t k) const { return perp(tangent(k)); }
  Vec2 point_at(std::size_t k, double s) const {  // s in [0, 1] along segment k
    return points[k] + s * (points[k + 1] - points[k]);
  }
  Vec2 velocity_at(std::size_t k, double s) const;  // linear between the nodes
  double max_speed() const;                         // max |v| over the nodes
  // Throws std::invalid_argument saying what is wrong: fewer than 2 points, a zero-length
  // segment, a velocity count that is neither 0 nor the point count, a negative thickness.
  void check() const;
};

// The rod moved rigidly by d (node velocities kept).
Rod translated(const Rod& rod, Vec2 d);

}  // namespace thinfsi::ghost