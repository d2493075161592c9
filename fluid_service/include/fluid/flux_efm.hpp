// Pullin's equilibrium flux method (EFM; D. I. Pullin, J. Comput. Phys. 34, 1980): kinetic
// flux-vector splitting. The flux through an x face is the flux of molecules crossing it, those
// with c_x > 0 drawn from the left equilibrium (Maxwellian) and those with c_x < 0 from the right:
//   F = F+(W_L) + F-(W_R).
// For a Maxwellian of density rho, velocity u and RT = p / rho, with s = u / sqrt(2 RT),
//   W± = erfc(-/+ s) / 2,   D± = ± sqrt(RT / (2 pi)) exp(-s^2),
// the half-range moments of c_x are
//   M1± = rho (u W± + D±),  M2± = rho ((u^2 + RT) W± + u D±),
//   M3± = rho ((u^3 + 3 u RT) W± + (u^2 + 2 RT) D±),
// and the split fluxes are
//   mass M1±,  x momentum M2±,  y momentum v M1±,
//   energy M3± / 2 + (v^2 / 2 + e - RT / 2) M1±,   e = RT / (gamma - 1).
// The energy term carries, with each molecule crossing, the mean energy that is independent of
// c_x: the tangential kinetic energy and the internal energy of every degree of freedom other
// than the x translation (e - RT/2 per unit mass, right for any gamma: the x translation holds
// RT/2 of e). Summing + and - halves of one state gives the Euler flux exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace fluid {

namespace efm_detail {

// F+ (sign = +1) or F- (sign = -1) of one state.
inline Conserved half_flux(const Primitive& w, double sign, const Gas& gas) {
  const double rt = w.p / w.rho;
  const double s = w.u / std::sqrt(2.0 * rt);
  const double W = 0.5 * std::erfc(-sign * s);
  const double D = sign * std::sqrt(rt * (0.5 / std::numbers::pi)) * std::exp(-s * s);
  const double m1 = w.rho * (w.u * W + D);
  const double m2 = w.rho * ((w.u * w.u + rt) * W + w.u * D);
  const double m3 = w.rho * ((w.u * w.u + 3.0 * rt) * w.u * W + (w.u * w.u + 2.0 * rt) * D);
  const double e_other = 0.5 * w.v * w.v + rt / (gas.gamma - 1.0) - 0.5 * rt;
  return {m1, m2, w.v * m1, 0.5 * m3 + e_other * m1};
}

}  // namespace efm_detail

struct EfmFlux {
  FluxResult operator()(const Primitive& left, const Primitive& right, const Gas& gas) const {
    const double cl = std::sqrt(gas.gamma * left.p / left.rho);
    const double cr = std::sqrt(gas.gamma * right.p / right.rho);
    return {efm_detail::half_flux(left, 1.0, gas) + efm_detail::half_flux(right, -1.0, gas),
            std::max(std::abs(left.u) + cl, std::abs(right.u) + cr)};
  }
};

}  // namespace fluid
