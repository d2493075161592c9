// The rod: parameters, assembly, mass, loads, interface, energies, checkpoint (see rod.hpp).
// Newmark stepping and the static solve are in newmark.cpp.
#include "rod/rod.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace thinfsi::rod {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("rod: " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::vector<Vec2> straight_nodes(Vec2 a, Vec2 b, int n_elements) {
  require(n_elements >= 1, "a straight rod needs n_elements >= 1, got " +
                               std::to_string(n_elements) + "; give the number of elements");
  std::vector<Vec2> nodes(static_cast<size_t>(n_elements) + 1);
  for (int i = 0; i <= n_elements; ++i) {
    const double s = static_cast<double>(i) / n_elements;
    nodes[i] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)};
  }
  nodes.back() = b;
  return nodes;
}

Rod::Rod(RodParams params) : p_(std::move(params)) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(positive(p_.material.E), "material E = " + num(p_.material.E) +
                                       " Pa must be > 0 (Young's modulus); set it to e.g. 6e9");
  require(positive(p_.material.rho),
          "material rho = " + num(p_.material.rho) + " kg/m^3 must be > 0 (density)");
  require(positive(p_.section.A), "section A = " + num(p_.section.A) + " m^2 must be > 0");
  require(positive(p_.section.I), "section I = " + num(p_.section.I) + " m^4 must be > 0");
  require(std::isfinite(p_.section.thickness) && p_.section.thickness >= 0,
          "section thickness = " + num(p_.section.thickness) + " m must be >= 0");
  require(p_.nodes.size() >= 2,
          "the rod needs at least 2 nodes (1 element), got " + std::to_string(p_.nodes.size()));
  const auto& nw = p_.newmark;
  require(nw.beta > 0 && nw.beta <= 0.5,
          "newmark beta = " + num(nw.beta) +
              " must lie in (0, 0.5] (implicit, unconditionally stable with gamma >= 0.5 and "
              "beta >= gamma/2); use 0.25 (trapezoidal) or 0.5 (the paper's dissipative choice)");
  require(nw.gamma >= 0.5 && nw.gamma <= 1.5,
          "newmark gamma = " + num(nw.gamma) + " must lie in [0.5, 1.5]; use 0.5 or 1");
  require(positive(nw.tol) && nw.tol < 1,
          "newmark tol = " + num(nw.tol) + " must lie in (0, 1); use e.g. 1e-10");
  require(nw.max_iter >= 1 && nw.max_iter <= 200,
          "newmark max_iter = " + std::to_string(nw.max_iter) + " must lie in [1, 200]");
  rule_ = gauss_rule(p_.quadrature_points_per_element);

  const int ne = num_elements(), nd = num_dofs();
  elements_.resize(ne);
  m_trans_.resize(ne);
  m_rot_.resize(ne);
  const double E = p_.material.E, rho = p_.material.rho, A = p_.section.A, I = p_.section.I;
  for (int e = 0; e < ne; ++e) {
    const Vec2 a = p_.nodes[e], b = p_.nodes[e + 1];
    require(std::isfinite(a.x) && std::isfinite(a.y),
            "node " + std::to_string(e) + " has a non-finite coordinate");
    const double L = std::hypot(b.x - a.x, b.y - a.y);
    require(std::isfinite(L) && L > 0, "nodes " + std::to_string(e) + " and " +
                                           std::to_string(e + 1) + " coincide at (" + num(a.x) +
                                           ", " + num(a.y) + "); remove the repeated point");
    elements_[e] = {E * A, E * I, L, (b.x - a.x) / L, (b.y - a.y) / L};
    m_trans_[e] = rho * A * L / 6;  // consistent mass of linear interpolation, rho A L/6 [2 1; 1 2]
    m_rot_[e] = rho * I * L / 6;    // rotary inertia, rho I L/6 [2 1; 1 2]
  }

  fixed_.assign(nd, 0);
  for (const Support& s : p_.supports) {
    require(s.node >= 0 && s.node < num_nodes(), "support at node " + std::to_string(s.node) +
                                                     " is outside the rod (nodes 0 to " +
                                                     std::to_string(num_nodes() - 1) + ")");
    if (s.x) fixed_[3 * s.node] = 1;
    if (s.y) fixed_[3 * s.node + 1] = 1;
    if (s.theta) fixed_[3 * s.node + 2] = 1;
  }

  x_.assign(nd, 0);
  for (int a = 0; a < num_nodes(); ++a)
    x_[3 * a] = p_.nodes[a].x, x_[3 * a + 1] = p_.nodes[a].y;
  v_.assign(nd, 0);
  a_.assign(nd, 0);
  p_plus_.assign(num_quadrature_points(), 0);
  p_minus_.assign(num_quadrature_points(), 0);
  nodal_.assign(nd, 0);
  for (auto* w : {&xt_, &xn_, &an_, &f_, &fext_, &r_, &ma_, &xo_, &ro_, &d_})
    w->assign(nd, 0);
  J_ = BandedMatrix(nd, 5, 5);
}

void Rod::set_state(std::span<const double> x, std::span<const double> v) {
  const size_t nd = num_dofs();
  require(x.size() == nd && v.size() == nd,
          "set_state needs " + std::to_string(nd) + " positions and velocities, got " +
              std::to_string(x.size()) + " and " + std::to_string(v.size()));
  for (size_t i = 0; i < nd; ++i) {
    require(std::isfinite(x[i]) && std::isfinite(v[i]),
            "set_state: dof " + std::to_string(i) + " is not finite");
    if (fixed_[i]) {
      require(x[i] == x_[i] && v[i] == 0, "set_state: dof " + std::to_string(i) + " (node " +
                                              std::to_string(i / 3) +
                                              ") is restrained; keep its value and zero velocity");
    }
  }
  std::copy(x.begin(), x.end(), x_.begin());
  std::copy(v.begin(), v.end(), v_.begin());
}

double Rod::assemble(std::span<const double> x, std::span<double> f, BandedMatrix* K) const {
  std::fill(f.begin(), f.end(), 0.0);
  if (K) K->set_zero();
  double scale = 0;
  Vec6 fe;
  Mat6 Ke;
  for (int e = 0; e < num_elements(); ++e) {
    const Vec6 qe = Eigen::Map<const Vec6>(x.data() + 3 * e);
    if (K) {
      element_force_tangent(elements_[e], qe, fe, Ke);
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
          (*K)(3 * e + i, 3 * e + j) += Ke(i, j);
    } else {
      element_force(elements_[e], qe, fe);
    }
    for (int i = 0; i < 6; ++i)
      f[3 * e + i] += fe[i];
    scale = std::max(scale, fe.cwiseAbs().maxCoeff());
  }
  return scale;
}

void Rod::add_mass(BandedMatrix& K, double c) const {
  for (int e = 0; e < num_elements(); ++e) {
    for (int d = 0; d < 3; ++d) {
      const double m = c * (d < 2 ? m_trans_[e] : m_rot_[e]);
      const int i = 3 * e + d, j = i + 3;
      K(i, i) += 2 * m, K(j, j) += 2 * m, K(i, j) += m, K(j, i) += m;
    }
  }
}

void Rod::mass_multiply(std::span<const double> a, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  for (int e = 0; e < num_elements(); ++e) {
    for (int d = 0; d < 3; ++d) {
      const double m = d < 2 ? m_trans_[e] : m_rot_[e];
      const int i = 3 * e + d, j = i + 3;
      out[i] += m * (2 * a[i] + a[j]);
      out[j] += m * (a[i] + 2 * a[j]);
    }
  }
}

void Rod::pressure_forces(std::span<double> f) const {
  std::copy(nodal_.begin(), nodal_.end(), f.begin());
  double dp[4];
  Vec6 fe;
  for (int e = 0; e < num_elements(); ++e) {
    bool any = false;
    for (int g = 0; g < rule_.n; ++g) {
      dp[g] = p_minus_[e * rule_.n + g] - p_plus_[e * rule_.n + g];
      any = any || dp[g] != 0;
    }
    if (!any) continue;
    const Vec6 qe = Eigen::Map<const Vec6>(x_.data() + 3 * e);
    fe.setZero();
    add_pressure_forces(element_kinematics(elements_[e], qe), rule_, {dp, size_t(rule_.n)}, fe);
    for (int i = 0; i < 6; ++i)
      f[3 * e + i] += fe[i];
  }
}

std::vector<QuadraturePoint> Rod::quadrature_points() const {
  std::vector<QuadraturePoint> pts;
  pts.reserve(num_quadrature_points());
  for (int e = 0; e < num_elements(); ++e) {
    const Vec6 qe = Eigen::Map<const Vec6>(x_.data() + 3 * e);
    const ElementKinematics k = element_kinematics(elements_[e], qe);
    for (int g = 0; g < rule_.n; ++g) {
      const CurvePoint c = centerline_point(k, qe, rule_.xi[g]);
      const double ds = std::hypot(c.dx_dxi.x, c.dx_dxi.y);
      pts.push_back({c.x, {-c.dx_dxi.y / ds, c.dx_dxi.x / ds}, ds * rule_.w[g], e, rule_.xi[g]});
    }
  }
  return pts;
}

void Rod::set_face_pressures(std::span<const double> p_plus, std::span<const double> p_minus) {
  const size_t nq = num_quadrature_points();
  require(p_plus.size() == nq && p_minus.size() == nq,
          "set_face_pressures needs one pressure per quadrature point on each face (" +
              std::to_string(nq) + "), got " + std::to_string(p_plus.size()) + " and " +
              std::to_string(p_minus.size()));
  for (size_t i = 0; i < nq; ++i) {
    require(std::isfinite(p_plus[i]) && std::isfinite(p_minus[i]),
            "set_face_pressures: pressure at quadrature point " + std::to_string(i) + " (element " +
                std::to_string(i / rule_.n) + ") is not finite");
  }
  std::copy(p_plus.begin(), p_plus.end(), p_plus_.begin());
  std::copy(p_minus.begin(), p_minus.end(), p_minus_.begin());
}

void Rod::set_nodal_forces(std::span<const double> f) {
  require(f.size() == nodal_.size(), "set_nodal_forces needs 3 values per node (" +
                                         std::to_string(nodal_.size()) + "), got " +
                                         std::to_string(f.size()));
  for (size_t i = 0; i < f.size(); ++i)
    require(std::isfinite(f[i]), "set_nodal_forces: dof " + std::to_string(i) + " is not finite");
  std::copy(f.begin(), f.end(), nodal_.begin());
}

InterfaceGeometry Rod::interface() const {
  return interface_geometry(elements_, x_, v_, p_.section.thickness, p_.interface_midpoints);
}

double Rod::max_interface_speed() const {
  double s = 0;
  for (const Vec2& v : interface().velocities)
    s = std::max(s, std::hypot(v.x, v.y));
  return s;
}

double Rod::kinetic_energy() const {
  mass_multiply(v_, ma_);
  double k = 0;
  for (int i = 0; i < num_dofs(); ++i)
    k += v_[i] * ma_[i];
  return 0.5 * k;
}

double Rod::membrane_energy() const {
  double u = 0;
  for (int e = 0; e < num_elements(); ++e)
    u += element_energy(elements_[e], Eigen::Map<const Vec6>(x_.data() + 3 * e)).membrane;
  return u;
}

double Rod::bending_energy() const {
  double u = 0;
  for (int e = 0; e < num_elements(); ++e)
    u += element_energy(elements_[e], Eigen::Map<const Vec6>(x_.data() + 3 * e)).bending;
  return u;
}

Eigen::VectorXd Rod::internal_force() const {
  Eigen::VectorXd f(num_dofs());
  assemble(x_, {f.data(), size_t(f.size())}, nullptr);
  return f;
}

Eigen::VectorXd Rod::external_force() const {
  Eigen::VectorXd f(num_dofs());
  pressure_forces({f.data(), size_t(f.size())});
  return f;
}

Eigen::MatrixXd Rod::tangent_dense() const {
  BandedMatrix K(num_dofs(), 5, 5);
  std::vector<double> f(num_dofs());
  assemble(x_, f, &K);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(num_dofs(), num_dofs());
  for (int i = 0; i < num_dofs(); ++i)
    for (int j = std::max(0, i - 5); j <= std::min(num_dofs() - 1, i + 5); ++j)
      D(i, j) = K(i, j);
  return D;
}

Eigen::MatrixXd Rod::mass_dense() const {
  BandedMatrix M(num_dofs(), 5, 5);
  add_mass(M, 1.0);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(num_dofs(), num_dofs());
  for (int i = 0; i < num_dofs(); ++i)
    for (int j = std::max(0, i - 5); j <= std::min(num_dofs() - 1, i + 5); ++j)
      D(i, j) = M(i, j);
  return D;
}

// Layout: [n_dofs, n_quadrature, time, x, v, a, p_plus, p_minus, nodal forces].
std::vector<double> Rod::save_state() const {
  std::vector<double> s{double(num_dofs()), double(num_quadrature_points()), time_};
  for (const auto* part : {&x_, &v_, &a_, &p_plus_, &p_minus_, &nodal_})
    s.insert(s.end(), part->begin(), part->end());
  return s;
}

void Rod::restore_state(std::span<const double> s) {
  const size_t nd = num_dofs(), nq = num_quadrature_points();
  const size_t expected = 3 + 4 * nd + 2 * nq;
  require(s.size() == expected && s[0] == double(nd) && s[1] == double(nq),
          "restore_state: the saved state (" + std::to_string(s.size()) +
              " numbers) is not from a rod with " + std::to_string(nd) + " dofs and " +
              std::to_string(nq) + " quadrature points (expected " + std::to_string(expected) +
              "); restore into a rod built from the same parameters");
  time_ = s[2];
  auto it = s.begin() + 3;
  for (auto* part : {&x_, &v_, &a_, &p_plus_, &p_minus_, &nodal_}) {
    std::copy(it, it + part->size(), part->begin());
    it += part->size();
  }
}

}  // namespace thinfsi::rod