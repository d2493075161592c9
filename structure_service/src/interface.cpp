// The interface reported to the fluid (see interface.hpp).
#include "rod/interface.hpp"

namespace thinfsi::rod {

InterfaceGeometry interface_geometry(std::span<const ElementRef> elements,
                                     std::span<const double> q, std::span<const double> v,
                                     double thickness, bool midpoints) {
  InterfaceGeometry g;
  g.thickness = thickness;
  const size_t ne = elements.size();
  const size_t np = midpoints ? 2 * ne + 1 : ne + 1;
  g.points.reserve(np);
  g.velocities.reserve(np);
  for (size_t e = 0; e <= ne; ++e) {
    g.points.push_back({q[3 * e], q[3 * e + 1]});
    g.velocities.push_back({v[3 * e], v[3 * e + 1]});
    if (!midpoints || e == ne) continue;
    const Vec6 qe = Eigen::Map<const Vec6>(q.data() + 3 * e);
    const Vec6 ve = Eigen::Map<const Vec6>(v.data() + 3 * e);
    const ElementKinematics k = element_kinematics(elements[e], qe);
    const double nx = -k.ey, ny = k.ex;
    const double dt = k.t1 - k.t2;
    g.points.push_back(
        {0.5 * (qe[0] + qe[3]) + k.l / 8 * dt * nx, 0.5 * (qe[1] + qe[4]) + k.l / 8 * dt * ny});
    const double dvx = ve[3] - ve[0], dvy = ve[4] - ve[1];
    const double l_dot = k.ex * dvx + k.ey * dvy;
    const double beta_dot = (nx * dvx + ny * dvy) / k.l;
    const double along_n = (l_dot * dt + k.l * (ve[2] - ve[5])) / 8;
    const double along_e = -k.l * dt * beta_dot / 8;
    g.velocities.push_back({0.5 * (ve[0] + ve[3]) + along_n * nx + along_e * k.ex,
                            0.5 * (ve[1] + ve[4]) + along_n * ny + along_e * k.ey});
  }
  return g;
}

}  // namespace thinfsi::rod