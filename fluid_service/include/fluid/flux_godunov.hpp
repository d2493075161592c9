// Godunov's flux: the Euler flux of the exact Riemann solution on the face, F = f(W(0))
// (Toro section 6.2, eq. 6.22), with the star state of exact_riemann.hpp (Newton from Toro's
// adaptive initial guess). Data that generate vacuum take the exact vacuum solution (Toro 4.6)
// instead of throwing.
//
// The sampling at x/t = 0 is written out here rather than calling RiemannSolution::sample():
// behind a rarefaction the density follows from the sound speed, rho* = gamma p* / c*^2, which
// saves the second power of the isentrope.
#pragma once

#include <cmath>

#include "fluid/exact_riemann.hpp"
#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace thinfsi::fluid {

namespace godunov_detail {

// W(0) of the left wave of (k, p*, u*) if the face lies left of the contact (Toro 4.5); the right
// wave is its mirror image. `isentrope` is (p*/p_K)^((gamma - 1)/(2 gamma)) from the Newton
// iteration (rarefactions only).
inline Primitive left_wave_at_zero(const Primitive& k, double p_star, double u_star,
                                   double isentrope, const Gas& gas) {
  const double g = gas.gamma;
  const double ck = std::sqrt(g * k.p / k.rho), ratio = p_star / k.p;
  if (ratio > 1.0) {  // shock, speed eq. 4.52, density behind eq. 4.50
    const double S = k.u - ck * std::sqrt((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g));
    const double r = (g - 1.0) / (g + 1.0);
    const Primitive behind{k.rho * (ratio + r) / (r * ratio + 1.0), u_star, k.v, p_star};
    return S >= 0.0 ? k : behind;
  }
  const double c_star = ck * isentrope;  // eq. 4.54
  const double head = k.u - ck, tail = u_star - c_star;
  if (head >= 0.0) return k;
  if (tail <= 0.0) return {g * p_star / (c_star * c_star), u_star, k.v, p_star};
  return riemann_detail::left_fan(k, ck, 0.0, gas);  // transonic fan, eq. 4.56
}

}  // namespace godunov_detail

struct GodunovFlux {
  static constexpr std::string_view name = "godunov";
  static constexpr bool resolves_contacts = true;
  Conserved operator()(const Primitive& left, const Primitive& right, const Gas& gas) const {
    if (left.rho == right.rho && left.u == right.u && left.p == right.p) {
      // no wave, at most a shear carried at speed u: W(0) is upwind (left if u >= 0, as sample())
      const Primitive w{left.rho, left.u, left.u >= 0.0 ? left.v : right.v, left.p};
      return physical_flux(w, gas);
    }
    const RiemannSolution sol = solve_riemann(left, right, gas);
    if (sol.vacuum) return physical_flux(sol.sample(0.0, gas), gas);
    using godunov_detail::left_wave_at_zero;
    using riemann_detail::mirror;
    // s = 0 <= u*: the face is left of the contact
    const Primitive w =
        0.0 <= sol.u_star ? left_wave_at_zero(left, sol.p_star, sol.u_star, sol.isentrope_left, gas)
                          : mirror(left_wave_at_zero(mirror(right), sol.p_star, -sol.u_star,
                                                     sol.isentrope_right, gas));
    return physical_flux(w, gas);
  }
};

}  // namespace thinfsi::fluid