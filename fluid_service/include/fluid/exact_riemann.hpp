// Exact Riemann solver of the 1D Euler equations for a perfect gas (Toro, "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", 3rd ed., chapter 4), with a passive tangential velocity.
//
// The star pressure p* is the root of the pressure function (Toro eq. 4.5)
//   f(p) = f_L(p) + f_R(p) + (u_R - u_L) = 0,
//   f_K(p) = (p - p_K) sqrt(A_K / (p + B_K))                          p > p_K (shock, eq. 4.6)
//          = 2 c_K / (gamma - 1) [(p / p_K)^((gamma - 1)/(2 gamma)) - 1]   p <= p_K
//          (rarefaction, 4.7)
//   A_K = 2 / ((gamma + 1) rho_K),  B_K = (gamma - 1) / (gamma + 1) p_K,
// found by Newton's method (eq. 4.44) from an initial guess chosen as in Toro's adaptive solver
// (section 9.5: PVRS, two-rarefaction or two-shock); u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2
// (eq. 4.9).
// Vacuum is generated when (Delta u)_crit = 2 (c_L + c_R)/(gamma - 1) <= u_R - u_L (eq. 4.40).
// The tangential velocity v is carried by the contact: v_L left of it, v_R right of it.
//
// Two entry points:
//   solve_riemann()   noexcept, flags vacuum and then samples the vacuum solution (Toro 4.6);
//                     this is what the Godunov flux uses in its inner loops;
//   ExactRiemann      throws std::domain_error naming both states when the data generate vacuum
//                     or are not physical (rho <= 0 or p <= 0); used by tests and diagnostics.
#pragma once

#include <algorithm>
#include <cmath>

#include "fluid/gas.hpp"

namespace thinfsi::fluid {

struct RiemannSolution {
  Primitive left, right;
  double p_star = 0, u_star = 0;
  bool vacuum = false;  // the data generate a vacuum between two rarefactions (p_star = 0)
  int iterations = 0;   // Newton iterations taken
  // (p*/p_K)^((gamma - 1)/(2 gamma)) = c*_K / c_K where wave K is a rarefaction (eq. 4.54)
  double isentrope_left = 1, isentrope_right = 1;

  // W(x/t) at the similarity coordinate s = x/t (Toro section 4.5, Fig. 4.14).
  Primitive sample(double s, const Gas& gas) const;

  // The extreme wave speeds: the left-going wave's fastest signal and the right-going wave's
  // (shock speed, or the rarefaction's head or tail, whichever is farther from zero).
  double max_abs_speed(const Gas& gas) const;
};

namespace riemann_detail {

// Stop when the relative Newton step 2|p_k+1 - p_k|/(p_k+1 + p_k) is below kTolerance: the
// iteration then converges quadratically, so p_k+1 is exact to about kTolerance^2 (round-off).
inline constexpr double kTolerance = 1e-8;
inline constexpr double kFloor = 1e-12;  // a guess or iterate below kFloor * p is reset to it
inline constexpr int kMaxIterations = 40;

// f_K(p) and f_K'(p) of Toro eqs. 4.6, 4.7, 4.37.
struct PressureFunction {
  double f, df;
  double pz = 1;  // (p / p_K)^((gamma - 1)/(2 gamma)) on the rarefaction branch
};

inline PressureFunction pressure_function(double p, const Primitive& w, double c, const Gas& gas) {
  const double g = gas.gamma;
  if (p > w.p) {  // shock
    const double A = 2.0 / ((g + 1.0) * w.rho), B = (g - 1.0) / (g + 1.0) * w.p;
    const double q = std::sqrt(A / (B + p));
    // pz to first order: used only if the converged p* lands just below p_K (a vanishing wave)
    return {(p - w.p) * q, q * (1.0 - 0.5 * (p - w.p) / (B + p)),
            1.0 + (g - 1.0) / (2.0 * g) * (p - w.p) / w.p};
  }
  const double ratio = p / w.p;  // rarefaction
  const double z = (g - 1.0) / (2.0 * g);
  const double pz = std::pow(ratio, z);
  return {2.0 * c / (g - 1.0) * (pz - 1.0), pz / (ratio * w.rho * c), pz};
}

// The initial guess (Toro section 4.3.2), chosen adaptively as in section 9.5: the PVRS value if
// the pressure ratio is below 2 and it lies between p_L and p_R, else two-rarefaction (below
// both) or two-shock about the PVRS value.
inline double initial_guess(const Primitive& L, const Primitive& R, double cL, double cR,
                            const Gas& gas) {
  const double g = gas.gamma;
  const double p_min = std::min(L.p, R.p), p_max = std::max(L.p, R.p);
  // primitive-variable (PVRS)
  const double p_pv = 0.5 * (L.p + R.p) - 0.125 * (R.u - L.u) * (L.rho + R.rho) * (cL + cR);
  if (p_max / p_min < 2.0 && p_min <= p_pv && p_pv <= p_max) return p_pv;
  if (p_pv < p_min) {  // two-rarefaction (TRRS; exact for two rarefactions)
    const double z = (g - 1.0) / (2.0 * g);
    const double num = cL + cR - 0.5 * (g - 1.0) * (R.u - L.u);
    const double den = cL / std::pow(L.p, z) + cR / std::pow(R.p, z);
    return std::pow(num / den, 1.0 / z);
  }
  // two-shock (TSRS) about the PVRS value
  const double p0 = std::max(kFloor * p_min, p_pv);
  const double gL = std::sqrt(2.0 / ((g + 1.0) * L.rho) / (p0 + (g - 1.0) / (g + 1.0) * L.p));
  const double gR = std::sqrt(2.0 / ((g + 1.0) * R.rho) / (p0 + (g - 1.0) / (g + 1.0) * R.p));
  return std::max(kFloor * p_min, (gL * L.p + gR * R.p - (R.u - L.u)) / (gL + gR));
}

}  // namespace riemann_detail

// Star state by Newton iteration; never throws. Positive rho and p are assumed.
inline RiemannSolution solve_riemann(const Primitive& L, const Primitive& R,
                                     const Gas& gas) noexcept {
  using namespace riemann_detail;
  RiemannSolution s{L, R};
  const double g = gas.gamma;
  const double cL = std::sqrt(g * L.p / L.rho), cR = std::sqrt(g * R.p / R.rho);
  const double du = R.u - L.u;
  if (2.0 * (cL + cR) / (g - 1.0) <= du) {  // pressure positivity condition (eq. 4.40) violated
    s.vacuum = true;
    return s;
  }
  if (L.rho == R.rho && L.u == R.u && L.p == R.p) {  // no wave but (maybe) a shear: p* = p
    s.p_star = L.p, s.u_star = L.u;
    return s;
  }
  double p = initial_guess(L, R, cL, cR, gas);
  for (int k = 0; k < kMaxIterations; ++k) {
    const PressureFunction fL = pressure_function(p, L, cL, gas);
    const PressureFunction fR = pressure_function(p, R, cR, gas);
    double p_new = p - (fL.f + fR.f + du) / (fL.df + fR.df);  // eq. 4.44
    p_new = std::max(p_new, kFloor * p);  // Toro: a negative iterate is reset near zero
    const double change = 2.0 * std::abs(p_new - p) / (p_new + p);
    s.iterations = k + 1;
    // u* (eq. 4.9) at p_new from the values at p, to first order: the neglected term is of the
    // order of the squared step, below round-off once the iteration has converged
    s.u_star = 0.5 * (L.u + R.u) + 0.5 * ((fR.f - fL.f) + (fR.df - fL.df) * (p_new - p));
    // likewise (p_new/p_K)^z = (p/p_K)^z (1 + z (p_new - p)/p)
    const double dz = (g - 1.0) / (2.0 * g) * (p_new - p) / p;
    s.isentrope_left = fL.pz * (1.0 + dz), s.isentrope_right = fR.pz * (1.0 + dz);
    p = p_new;
    if (change < kTolerance) break;
  }
  s.p_star = p;
  return s;
}

namespace riemann_detail {

// Density next to the contact on the side of state k (eq. 4.50 behind a shock, 4.53 after a fan).
inline double star_density(const Primitive& k, double p_star, const Gas& gas) {
  const double g = gas.gamma, ratio = p_star / k.p, r = (g - 1.0) / (g + 1.0);
  return ratio > 1.0 ? k.rho * (ratio + r) / (r * ratio + 1.0) : k.rho * std::pow(ratio, 1.0 / g);
}

// Inside a left fan at s (eq. 4.56); for a right fan call with u -> -u, s -> -s, and flip u back.
inline Primitive left_fan(const Primitive& k, double ck, double s, const Gas& gas) {
  const double g = gas.gamma, gm1 = g - 1.0, gp1 = g + 1.0;
  const double base = 2.0 / gp1 + gm1 / (gp1 * ck) * (k.u - s);
  return {k.rho * std::pow(base, 2.0 / gm1), 2.0 / gp1 * (ck + 0.5 * gm1 * k.u + s), k.v,
          k.p * std::pow(base, 2.0 * g / gm1)};
}

inline Primitive mirror(Primitive w) {
  return {w.rho, -w.u, w.v, w.p};
}

// The left half (s <= u*) of the solution; the right half is its mirror image.
inline Primitive sample_left(const Primitive& k, double p_star, double u_star, double s,
                             const Gas& gas) {
  const double g = gas.gamma;
  const double ck = std::sqrt(g * k.p / k.rho), ratio = p_star / k.p;
  if (ratio > 1.0) {  // shock of speed eq. 4.52
    const double S = k.u - ck * std::sqrt((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g));
    return s <= S ? k : Primitive{star_density(k, p_star, gas), u_star, k.v, p_star};
  }
  // rarefaction: head u_K - c_K, tail u* - c*_K (eqs. 4.53-4.55)
  if (s <= k.u - ck) return k;
  const double c_star = ck * std::pow(ratio, (g - 1.0) / (2.0 * g));
  if (s >= u_star - c_star) return {star_density(k, p_star, gas), u_star, k.v, p_star};
  return left_fan(k, ck, s, gas);
}

// Toro 4.6.3: left state, left fan, vacuum, right fan, right state.
inline Primitive sample_vacuum(const Primitive& L, const Primitive& R, double s, const Gas& gas) {
  const double g = gas.gamma;
  const double cL = std::sqrt(g * L.p / L.rho), cR = std::sqrt(g * R.p / R.rho);
  if (s <= L.u - cL) return L;
  if (s >= R.u + cR) return R;
  if (s < L.u + 2.0 * cL / (g - 1.0)) return left_fan(L, cL, s, gas);
  if (s > R.u - 2.0 * cR / (g - 1.0)) return mirror(left_fan(mirror(R), cR, -s, gas));
  return {0.0, s, 0.0, 0.0};
}

}  // namespace riemann_detail

// Sampling (Toro section 4.5, Fig. 4.14).
inline Primitive RiemannSolution::sample(double s, const Gas& gas) const {
  using namespace riemann_detail;
  if (vacuum) return sample_vacuum(left, right, s, gas);
  if (s <= u_star) return sample_left(left, p_star, u_star, s, gas);
  return mirror(sample_left(mirror(right), p_star, -u_star, -s, gas));
}

inline double RiemannSolution::max_abs_speed(const Gas& gas) const {
  const double g = gas.gamma;
  const double cL = std::sqrt(g * left.p / left.rho), cR = std::sqrt(g * right.p / right.rho);
  if (vacuum) {
    return std::max({std::abs(left.u - cL), std::abs(right.u + cR),
                     std::abs(left.u + 2.0 * cL / (g - 1.0)),
                     std::abs(right.u - 2.0 * cR / (g - 1.0))});
  }
  // One wave, written as a left wave (mirror the right one): its extreme signal speeds.
  auto extreme = [&](double uk, double ck, double pk, double ustar) {
    const double ratio = p_star / pk;
    if (ratio > 1.0)
      return std::abs(uk - ck * std::sqrt((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)));
    return std::max(std::abs(uk - ck),
                    std::abs(ustar - ck * std::pow(ratio, (g - 1.0) / (2.0 * g))));
  };
  return std::max(extreme(left.u, cL, left.p, u_star), extreme(-right.u, cR, right.p, -u_star));
}

// The throwing interface: checks the data, solves, samples.
class ExactRiemann {
 public:
  // Throws std::domain_error (naming both states) if rho <= 0 or p <= 0 on either side, or if the
  // data generate a vacuum (eq. 4.40).
  ExactRiemann(const Primitive& left, const Primitive& right, const Gas& gas);

  double p_star() const { return sol_.p_star; }
  double u_star() const { return sol_.u_star; }
  int iterations() const { return sol_.iterations; }
  const RiemannSolution& solution() const { return sol_; }
  Primitive sample(double s) const { return sol_.sample(s, gas_); }  // W(x/t)
  // Density just left and right of the contact (eqs. 4.50, 4.53 or their right-wave versions).
  double rho_star_left() const {
    return riemann_detail::star_density(sol_.left, sol_.p_star, gas_);
  }
  double rho_star_right() const {
    return riemann_detail::star_density(sol_.right, sol_.p_star, gas_);
  }

 private:
  RiemannSolution sol_;
  Gas gas_;
};

}  // namespace thinfsi::fluid