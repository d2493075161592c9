// Toro's HLLC flux (Toro, Spruce & Speares 1994; Toro section 10.4) with Einfeldt's wave-speed
// estimates (HLLE, Einfeldt 1988; Toro eq. 10.52), built on the Roe averages u~, c~:
//   S_L = min(u_L - c_L, u~ - c~),   S_R = max(u_R + c_R, u~ + c~),
//   S*  = (p_R - p_L + rho_L u_L (S_L - u_L) - rho_R u_R (S_R - u_R))
//         / (rho_L (S_L - u_L) - rho_R (S_R - u_R))                             (eq. 10.37)
//   U*K = rho_K (S_K - u_K) / (S_K - S*)
//         (1, S*, v_K, E_K / rho_K + (S* - u_K) (S* + p_K / (rho_K (S_K - u_K))))  (eq. 10.39)
// The four cases of eq. 10.26 are summed branch-free. Each wave K of speed S_K adds its jump
// S_K (U_after - U_before) (Rankine-Hugoniot) to F_L where S_K < 0, or subtracts it from F_R where
// S_K > 0; the mean of the two ways of writing eq. 10.26 is
//   F = (F_L + F_R)/2 - (|S_L| (U*L - U_L) + |S*| (U*R - U*L) + |S_R| (U_R - U*R)) / 2,
// (equal to eq. 10.26 because HLLC satisfies the consistency condition, Toro eq. 10.21), in the
// same form as Roe's flux and mirror-symmetric term by term.
// The tangential velocity is carried by the contact S*; isolated contacts and shear waves are
// resolved exactly.
#pragma once

#include <algorithm>
#include <cmath>

#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace thinfsi::fluid {

namespace hllc_detail {

inline Conserved star_state(const Primitive& w, double E, double S, double s_star) {
  const double a = S - w.u;
  const double coef = w.rho * (a / (S - s_star));
  return {coef, coef * s_star, coef * w.v,
          coef * (E / w.rho + (s_star - w.u) * (s_star + w.p / (w.rho * a)))};
}

}  // namespace hllc_detail

struct HllcFlux {
  static constexpr std::string_view name = "hllc";
  static constexpr bool resolves_contacts = true;
  Conserved operator()(const Primitive& l, const Primitive& r, const Gas& gas) const {
    const double g = gas.gamma, gm1 = g - 1.0;
    const Conserved Ul = to_conserved(l, gas), Ur = to_conserved(r, gas);
    const double cl = std::sqrt(g * l.p / l.rho), cr = std::sqrt(g * r.p / r.rho);
    // Roe averages for Einfeldt's estimates
    const double sl = std::sqrt(l.rho), sr = std::sqrt(r.rho), w = 1.0 / (sl + sr);
    const double u = (sl * l.u + sr * r.u) * w, v = (sl * l.v + sr * r.v) * w;
    const double H = (sl * (Ul.E + l.p) / l.rho + sr * (Ur.E + r.p) / r.rho) * w;
    const double c = std::sqrt(gm1 * (H - 0.5 * (u * u + v * v)));
    const double SL = std::min(l.u - cl, u - c), SR = std::max(r.u + cr, u + c);
    const double ml = l.rho * (SL - l.u), mr = r.rho * (SR - r.u);  // mass fluxes through S_K
    const double s_star = ((r.p - l.p) + (ml * l.u - mr * r.u)) / (ml - mr);
    const Conserved Usl = hllc_detail::star_state(l, Ul.E, SL, s_star);
    const Conserved Usr = hllc_detail::star_state(r, Ur.E, SR, s_star);
    const Conserved d =
        (std::abs(SL) * (Usl - Ul) + std::abs(SR) * (Ur - Usr)) + std::abs(s_star) * (Usr - Usl);
    return 0.5 * ((physical_flux(l, gas) + physical_flux(r, gas)) - d);
  }
};

}  // namespace thinfsi::fluid