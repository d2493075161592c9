// Newmark stepping solved by Newton-Raphson, the static solve, the initial acceleration
// (docs/method.md section 2, paper eqs. 11-13; see newmark.hpp).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "rod/rod.hpp"

namespace thinfsi::rod {

namespace {

double max_abs(std::span<const double> v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

std::string history(const std::vector<double>& r) {
  std::ostringstream s;
  s.precision(3);
  for (size_t i = 0; i < r.size(); ++i)
    s << (i ? ", " : "") << r[i];
  return s.str();
}

}  // namespace

// Round-off floor of |R|_inf: positions carry a relative error of eps, which the stiffest element
// (E A / L) and the inertia term (2 rho A L / 6 / (beta dt^2)) turn into a force error. A residual
// below 64 eps X k_max cannot be told from zero. X is the largest coordinate or the rod's length.
double Rod::residual_floor(double mass_coefficient) const {
  double k_max = 0, length = 0;
  for (size_t e = 0; e < elements_.size(); ++e) {
    k_max = std::max(k_max, elements_[e].EA / elements_[e].L + 2 * mass_coefficient * m_trans_[e]);
    length += elements_[e].L;
  }
  double X = length;
  for (int a = 0; a < num_nodes(); ++a)
    X = std::max({X, std::abs(x_[3 * a]), std::abs(x_[3 * a + 1])});
  return 64 * std::numeric_limits<double>::epsilon() * X * k_max;
}

void Rod::solve_in_place(BandedMatrix& J, std::span<double> r, const char* what) const {
  for (int i = 0; i < num_dofs(); ++i)
    if (fixed_[i]) J.eliminate(i);
  if (block_.factor(J)) {  // the usual case: symmetric positive definite, 3x3 block-tridiagonal
    block_.solve(r);
    return;
  }
  const int col = J.factor();  // banded LDL^T, else LU with partial pivoting
  if (col >= 0) {
    throw ConvergenceError(std::string("rod: ") + what + ": the system matrix is singular at dof " +
                           std::to_string(col) + " (node " + std::to_string(col / 3) +
                           "); restrain enough dofs to stop rigid-body motion");
  }
  J.solve(r);
}

void Rod::initialize_acceleration() {
  pressure_forces(fext_);
  assemble(x_, f_, nullptr);
  for (int i = 0; i < num_dofs(); ++i)
    r_[i] = fixed_[i] ? 0 : fext_[i] - f_[i];
  J_.set_zero();
  add_mass(J_, 1.0);
  solve_in_place(J_, r_, "initial acceleration");
  std::copy(r_.begin(), r_.end(), a_.begin());
}

double Rod::residual(double c, double floor) {
  const int nd = num_dofs();
  const double f_scale = assemble(xn_, f_, &J_);
  double ma_scale = 0;
  if (c > 0) {
    for (int i = 0; i < nd; ++i)
      an_[i] = c * (xn_[i] - xt_[i]);  // a_n+1 (eq. 11)
    mass_multiply(an_, ma_);
    ma_scale = max_abs(ma_);
  }
  for (int i = 0; i < nd; ++i)
    r_[i] = fixed_[i] ? 0 : (c > 0 ? ma_[i] : 0.0) + f_[i] - fext_[i];
  report_.scale = std::max({f_scale, max_abs(fext_), ma_scale});
  report_.threshold = std::max(p_.newmark.tol * report_.scale, floor);
  return max_abs(r_);
}

double Rod::merit(std::span<const double> x, double c) const {
  double pi = 0;
  for (int e = 0; e < num_elements(); ++e) {
    const ElementEnergy u = element_energy(elements_[e], Eigen::Map<const Vec6>(x.data() + 3 * e));
    pi += u.membrane + u.bending;
  }
  for (int i = 0; i < num_dofs(); ++i)
    pi -= fext_[i] * x[i];
  if (c > 0) {
    for (int i = 0; i < num_dofs(); ++i)
      an_[i] = x[i] - xt_[i];
    mass_multiply(an_, ma_);
    double k = 0;
    for (int i = 0; i < num_dofs(); ++i)
      k += an_[i] * ma_[i];
    pi += 0.5 * c * k;
  }
  return pi;
}

// Newton-Raphson with the consistent Jacobian J = c M + K. A full step is kept whenever it lowers
// |R|_inf (always so near the solution, which keeps the quadratic rate). Otherwise the step is
// halved until the potential Pi (whose gradient is R; the load is held, so it exists) drops by the
// Armijo amount 1e-4 alpha R . dx: a slender rod's first linear step can stretch it enormously.
void Rod::newton(double c, double floor, const std::function<std::string()>& what) {
  const int nd = num_dofs();
  double rn = residual(c, floor);
  report_.residuals.push_back(rn);
  for (int it = 0;; ++it) {
    if (rn <= report_.threshold) return;
    if (!std::isfinite(rn) || it >= p_.newmark.max_iter) {
      std::ostringstream m;
      m << "rod: Newton-Raphson did not converge in the " << what() << " after " << it
        << " iterations (cap newmark.max_iter = " << p_.newmark.max_iter
        << "); residual |R|_inf history " << history(report_.residuals)
        << " N, needed <= " << report_.threshold << " N. The state is unchanged; ";
      m << (c > 0 ? "reduce dt, raise max_iter, or check the loads"
                  : "use more load steps or raise max_iter");
      throw ConvergenceError(m.str());
    }
    if (c > 0) add_mass(J_, c);
    std::copy(r_.begin(), r_.end(), ro_.begin());
    std::copy(r_.begin(), r_.end(), d_.begin());
    solve_in_place(J_, d_, c > 0 ? "Newmark step" : "static solve");  // d = J^-1 R; step -d
    double dec = 0;  // R . J^-1 R: the energy norm of the correction, the natural norm of Newton
    for (int i = 0; i < nd; ++i)
      dec += ro_[i] * d_[i];
    report_.decrements.push_back(std::sqrt(std::abs(dec)));
    std::copy(xn_.begin(), xn_.end(), xo_.begin());
    for (int i = 0; i < nd; ++i)
      xn_[i] = xo_[i] - d_[i];
    ++report_.iterations;
    const double rn_full = residual(c, floor);
    if (rn_full <= rn) {
      rn = rn_full;
    } else {
      double slope = 0;  // dPi/dalpha at alpha = 0 along -d
      for (int i = 0; i < nd; ++i)
        slope -= ro_[i] * d_[i];
      const double pi0 = merit(xo_, c);
      double alpha = 1;
      if (slope < 0) {
        const double pi_full = merit(xn_, c);
        if (!(std::isfinite(pi_full) && pi_full <= pi0 + 1e-4 * slope)) {
          for (int k = 0; k < 12; ++k) {
            alpha *= 0.5;
            for (int i = 0; i < nd; ++i)
              xn_[i] = xo_[i] - alpha * d_[i];
            const double pi = merit(xn_, c);
            if (std::isfinite(pi) && pi <= pi0 + 1e-4 * alpha * slope) break;
          }
        }
      }
      rn = alpha == 1 ? rn_full : residual(c, floor);
    }
    report_.residuals.push_back(rn);
  }
}

const StepReport& Rod::advance(double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw Error("rod: advance(dt): dt = " + std::to_string(dt) + " s must be finite and > 0");
  const double beta = p_.newmark.beta, gamma = p_.newmark.gamma;
  const double c = 1 / (beta * dt * dt);  // da_n+1/dx_n+1
  const int nd = num_dofs();

  pressure_forces(fext_);  // eq. (21) on x_n, held for the step
  for (int i = 0; i < nd; ++i) {
    xt_[i] = x_[i] + dt * v_[i] + dt * dt * (0.5 - beta) * a_[i];  // x~
    xn_[i] = xt_[i];  // predictor a_n+1 = 0, x = x~ (the paper's, eq. 12)
  }
  report_.iterations = 0;
  report_.residuals.clear();
  report_.decrements.clear();
  newton(c, residual_floor(c), [this, dt] {
    std::ostringstream what;
    what << "step from t = " << time_ << " s with dt = " << dt << " s";
    return what.str();
  });
  // Commit: a_n+1 from the converged x_n+1, then v_n+1 (eq. 11).
  for (int i = 0; i < nd; ++i) {
    const double a_new = c * (xn_[i] - xt_[i]);
    v_[i] += dt * ((1 - gamma) * a_[i] + gamma * a_new);
    a_[i] = a_new;
    x_[i] = xn_[i];
  }
  time_ += dt;
  return report_;
}

const StepReport& Rod::solve_static(int load_steps) {
  if (load_steps < 1)
    throw Error("rod: solve_static(load_steps = " + std::to_string(load_steps) + "): need >= 1");
  for (size_t i = 0; i < p_plus_.size(); ++i) {
    if (p_plus_[i] != 0 || p_minus_[i] != 0)
      throw Error(
          "rod: solve_static handles nodal forces only, but face pressures are set; "
          "reach a pressure-loaded equilibrium with advance() (beta = 0.5, gamma = 1 "
          "damps the motion)");
  }
  std::copy(x_.begin(), x_.end(), xn_.begin());
  const double floor = residual_floor(0.0);
  report_.iterations = 0;
  report_.residuals.clear();
  report_.decrements.clear();
  for (int s = 1; s <= load_steps; ++s) {
    const double lambda = double(s) / load_steps;
    for (int i = 0; i < num_dofs(); ++i)
      fext_[i] = lambda * nodal_[i];
    newton(0.0, floor, [s, load_steps] {
      return "static solve, load step " + std::to_string(s) + " of " + std::to_string(load_steps);
    });
  }
  std::copy(xn_.begin(), xn_.end(), x_.begin());
  std::fill(v_.begin(), v_.end(), 0.0);
  std::fill(a_.begin(), a_.end(), 0.0);
  return report_;
}

}  // namespace thinfsi::rod