// A 2D co-rotational rod: a chain of elements (element.hpp) with nodes carrying (x, y, theta), a
// constant mass matrix, supports, pressure and nodal loads, Newmark stepping (newmark.hpp), and the
// interface it shows to a fluid (interface.hpp). Numerics only: no files, no protobuf, no sockets.
//
// Dofs are numbered node by node, (x, y, theta) of node a at 3a .. 3a + 2, so an element couples
// dofs 3e .. 3e + 5 and every system matrix has half-bandwidth 5 (banded.hpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "rod/banded.hpp"
#include "rod/element.hpp"
#include "rod/error.hpp"
#include "rod/interface.hpp"
#include "rod/loads.hpp"
#include "rod/newmark.hpp"

namespace thinfsi::rod {

struct Material {
  double E = 0;    // Young's modulus [Pa]
  double rho = 0;  // density [kg/m^3]
};

struct Section {
  double A = 0;          // area per unit span [m^2]
  double I = 0;          // second moment of area [m^4]
  double thickness = 0;  // h_s, the thickness the fluid sees [m] (not used by the stiffness)
};

// Restrained dofs of one node; a restrained dof keeps its reference value.
struct Support {
  int node = 0;
  bool x = false, y = false, theta = false;
};

struct RodParams {
  Material material;
  Section section;
  std::vector<Vec2> nodes;  // reference centerline, node 0 to node N (straight: straight_nodes)
  std::vector<Support> supports;
  NewmarkParams newmark;
  int quadrature_points_per_element = 2;  // Gauss points where the rod asks for pressures
  bool interface_midpoints = true;        // report Hermite midpoints between nodes
};

// n_elements + 1 equally spaced nodes from a to b.
std::vector<Vec2> straight_nodes(Vec2 a, Vec2 b, int n_elements);

class Rod {
 public:
  // Checks the parameters (throws Error naming the bad value and the fix) and starts at rest in the
  // reference configuration with no load.
  explicit Rod(RodParams params);

  const RodParams& params() const { return p_; }
  int num_nodes() const { return static_cast<int>(p_.nodes.size()); }
  int num_elements() const { return num_nodes() - 1; }
  int num_dofs() const { return 3 * num_nodes(); }
  double time() const { return time_; }
  bool is_fixed(int dof) const { return fixed_[dof] != 0; }
  std::span<const ElementRef> elements() const { return elements_; }

  // State: (x, y, theta) per node, and its rates.
  std::span<const double> positions() const { return x_; }
  std::span<const double> velocities() const { return v_; }
  // Sets positions and velocities (initial conditions); restrained dofs must keep their reference
  // value and zero velocity. Then call initialize_acceleration().
  void set_state(std::span<const double> x, std::span<const double> v);
  // a_0 from M a_0 = F_ext - F_int(x_0) with the current load (the constructor starts with a = 0,
  // exact at rest in the reference configuration with no load).
  void initialize_acceleration();

  // Loads, held over the next steps until changed.
  int num_quadrature_points() const { return num_elements() * rule_.n; }
  std::vector<QuadraturePoint> quadrature_points() const;
  // Pressure on the + face (the side n points to) and the - face at each quadrature point.
  void set_face_pressures(std::span<const double> p_plus, std::span<const double> p_minus);
  // Dead nodal forces and moments, 3 per node (e.g. a tip load).
  void set_nodal_forces(std::span<const double> f);

  // One Newmark step to time() + dt with the loads held: the pressure forces of eq. (21) are taken
  // on the configuration at the start of the step (where the pressures were sampled). Throws
  // ConvergenceError and leaves the state unchanged when Newton does not converge.
  const StepReport& advance(double dt);
  // Static equilibrium F_int(x) = F_nodal by Newton with the load applied in load_steps equal
  // increments from the current configuration (velocities and accelerations set to zero). Pressure
  // loads are not handled here (they follow the geometry): throws Error if any is set.
  const StepReport& solve_static(int load_steps);
  const StepReport& last_report() const { return report_; }

  // Interface for a fluid.
  InterfaceGeometry interface() const;
  double max_interface_speed() const;

  // Energies.
  double kinetic_energy() const;   // v^T M v / 2
  double membrane_energy() const;  // sum of E A [L - l + l ln(l/L)]
  double bending_energy() const;   // sum of (2 E I / l)(t1^2 + t1 t2 + t2^2)

  // Global vectors and matrices at the current state (tests, diagnostics; dense matrices allocate).
  Eigen::VectorXd internal_force() const;
  Eigen::VectorXd external_force() const;  // eq. (21) on the current configuration + nodal forces
  Eigen::MatrixXd tangent_dense() const;
  Eigen::MatrixXd mass_dense() const;

  // Checkpoint: everything advance() depends on, as plain numbers; restore_state(save_state())
  // makes the following steps bitwise identical.
  std::vector<double> save_state() const;
  void restore_state(std::span<const double> state);

 private:
  // F_int (and, with K, the tangent) at x; returns max_e |f_e|_inf, the scale of the tolerance.
  double assemble(std::span<const double> x, std::span<double> f, BandedMatrix* K) const;
  void add_mass(BandedMatrix& K, double c) const;                              // K += c M
  void mass_multiply(std::span<const double> a, std::span<double> out) const;  // out = M a
  void pressure_forces(std::span<double> f) const;  // eq. (21) at x_, plus nodal forces
  double residual_floor(double mass_coefficient) const;
  // Newton-Raphson with a backtracking line search on R(x) = c M (x - xt_) + F_int(x) - fext_ = 0
  // from xn_ (c = 0: static). `what` names the solve in errors (built only on failure).
  void newton(double c, double floor, const std::function<std::string()>& what);
  // R at xn_ into r_ (and K + c M into J_); returns |R|_inf and sets report_.scale, threshold.
  double residual(double c, double floor);
  // The potential whose gradient is R: c/2 (x - xt)^T M (x - xt) + U(x) - fext . x.
  double merit(std::span<const double> x, double c) const;
  void solve_in_place(BandedMatrix& J, std::span<double> r, const char* what) const;

  RodParams p_;
  std::vector<ElementRef> elements_;
  GaussRule rule_;
  std::vector<char> fixed_;
  std::vector<double> m_trans_, m_rot_;  // rho A L_e / 6, rho I L_e / 6 per element
  double time_ = 0;
  std::vector<double> x_, v_, a_;
  std::vector<double> p_plus_, p_minus_, nodal_;
  StepReport report_;
  // Work space of advance() (no allocation per step).
  mutable std::vector<double> xt_, xn_, an_, f_, fext_, r_, ma_, xo_, ro_, d_;
  mutable BandedMatrix J_;
  mutable BlockTridiagonal3 block_;
};

}  // namespace thinfsi::rod