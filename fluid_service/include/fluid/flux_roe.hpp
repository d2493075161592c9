// Roe's flux with the Harten-Hyman entropy fix (Toro section 11.3 and 11.4.2; Harten & Hyman,
// J. Comput. Phys. 50, 1983; LeVeque, "Finite Volume Methods", 15.3.5).
//
// Roe averages (Toro eq. 11.60), with R = sqrt(rho_R / rho_L) written as weights:
//   u~ = (sqrt(rho_L) u_L + sqrt(rho_R) u_R) / (sqrt(rho_L) + sqrt(rho_R)), same for v~ and H~,
//   c~^2 = (gamma - 1) (H~ - (u~^2 + v~^2) / 2),  rho~ = sqrt(rho_L rho_R).
// Wave strengths (eqs. 11.68-11.70 for the 2D system), eigenvalues and right eigenvectors:
//   a1 = (dp - rho~ c~ du) / (2 c~^2)  lambda1 = u~ - c~  K1 = (1, u~ - c~, v~, H~ - u~ c~)
//   a2 = drho - dp / c~^2              lambda2 = u~      K2 = (1, u~, v~, (u~^2 + v~^2) / 2)
//   a3 = rho~ dv                       lambda3 = u~      K3 = (0, 0, 1, v~)
//   a4 = (dp + rho~ c~ du) / (2 c~^2)  lambda4 = u~ + c~  K4 = (1, u~ + c~, v~, H~ + u~ c~)
//   F = (F_L + F_R) / 2 - (1/2) sum_k |lambda_k| a_k K_k                      (eq. 11.29).
// Entropy fix (Harten-Hyman): for the acoustic wave k with the speeds lambda_k^- and lambda_k^+
// of the states on its two sides (U_L and U*L = U_L + a1 K1 for k = 1, U*R = U_R - a4 K4 and U_R
// for k = 4), a transonic rarefaction lambda^- < 0 < lambda^+ is split into a left-going part of
// speed lambda^- and a right-going part of speed lambda^+ with beta = (lambda^+ - lambda~) /
// (lambda^+ - lambda^-) of the strength going left; in the |lambda| form above this reads
//   |lambda_k| -> lambda~ - 2 beta lambda^-
//              = (lambda^+ (lambda~ - lambda^-) + lambda^- (lambda~ - lambda^+)) / (lambda^+ -
//              lambda^-),
// continuous with |lambda~| at lambda^- = 0 and at lambda^+ = 0.
// It is selected by a ternary, so the function stays branch-free.
// Positivity: Roe's flux is not positively conservative; where the linearisation's intermediate
// states U_L + a1 K1 and U_R - a4 K4 are not physical (Toro's test 2 at its first step:
// rho*L = 1 - 2 / c~ < 0; the expansion round a rod's tip), the flux is HLLE's instead, which is
// positively conservative (Einfeldt, Munz, Roe & Sjogreen, J. Comput. Phys. 92, 1991):
// RoeFlux::fallback.
//
#pragma once

#include <algorithm>
#include <cmath>

#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace thinfsi::fluid {

namespace roe_detail {

// |lambda~| with the Harten-Hyman fix, given the characteristic speeds on both sides of the wave.
inline double fixed_abs(double lam, double lam_minus, double lam_plus) {
  const bool transonic = lam_minus < 0.0 && lam_plus > 0.0;
  const double width = std::max(lam_plus - lam_minus, 1e-300);
  // lam - 2 beta lam^- written symmetrically (its mirror image swaps the two products)
  const double hh = (lam_plus * (lam - lam_minus) + lam_minus * (lam - lam_plus)) / width;
  return transonic ? hh : std::abs(lam);
}

// The characteristic speed m / rho + side c of one of Roe's intermediate states (rho, m, n, E),
// with its one division 1 / rho (side -1: the left wave's u - c, +1: the right one's u + c), the
// sound speed clipped at zero. `holds`: min(rho, c^2), positive where the state is physical (rho
// > 0 and p > 0); where it is not, the flux is not Roe's (RoeFlux::fallback).
inline double state_speed(double rho, double m, double n, double E, double side, const Gas& gas,
                          double& holds) {
  const double ir = 1.0 / std::max(rho, 1e-300);
  const double p = (gas.gamma - 1.0) * (E - 0.5 * (m * m + n * n) * ir);
  const double c2 = gas.gamma * p * ir;
  holds = std::min(rho, c2);
  return m * ir + side * std::sqrt(std::max(c2, 0.0));
}

// The physical flux of gas.hpp's physical_flux, given the state's total energy per volume E
// (the first half's, so that it is not computed again).
inline Conserved flux_of(const Primitive& q, double E) {
  return {q.rho * q.u, q.rho * q.u * q.u + q.p, q.rho * q.u * q.v, (E + q.p) * q.u};
}

}  // namespace roe_detail

// What the first half of Roe's flux hands to the second (RoeFlux::waves and from_waves), and its
// place in kRows scratch rows of a row sweep (fluid/flux.hpp "Two halves").
struct RoeWaves {
  static constexpr int kRows = 12;
  double u, v, H, c;             // Roe averages u~, v~, H~ and c~
  double a1, a2, a3, a4;         // wave strengths
  double El, Er;                 // the two states' total energies per volume
  double lam1_minus, lam4_plus;  // u_L - c_L and u_R + c_R, the fix's outer speeds

  void store(double* const* rows, int i) const {
    rows[0][i] = u, rows[1][i] = v, rows[2][i] = H, rows[3][i] = c;
    rows[4][i] = a1, rows[5][i] = a2, rows[6][i] = a3, rows[7][i] = a4;
    rows[8][i] = El, rows[9][i] = Er, rows[10][i] = lam1_minus, rows[11][i] = lam4_plus;
  }
  static RoeWaves load(const double* const* rows, int i) {
    return {rows[0][i], rows[1][i], rows[2][i], rows[3][i], rows[4][i],  rows[5][i],
            rows[6][i], rows[7][i], rows[8][i], rows[9][i], rows[10][i], rows[11][i]};
  }
};

// The flux is computed in two halves, the waves (Roe's averages and the wave strengths) and the
// flux from them (the entropy fix and eq. 11.29); operator() is one after the other. The solver's
// row sweeps run the halves as two loops over a block of faces (fluid/flux.hpp "Two halves"),
// with the same operations, so the same bits as operator().
struct RoeFlux {
  static constexpr std::string_view name = "roe";
  static constexpr bool resolves_contacts = true;
  using Waves = RoeWaves;

  // Six divisions a face, not eighteen (the flux's time is its chains of divisions and square
  // roots, docs/performance.md): 1/(gamma - 1) is a constant of the solver's loops; one division
  // gives 1/sqrt(rho_L), 1/sqrt(rho_R) and 1/(sqrt(rho_L) + sqrt(rho_R)) (d = 1/(a b (a + b)),
  // 1/a = b (a + b) d, ...), and with them sqrt(rho) H = (E + p) / sqrt(rho) and c =
  // sqrt(gamma p) / sqrt(rho); one 1/c~^2 serves the three wave strengths; each intermediate
  // state's speed takes one 1/rho (state_speed); the physical fluxes take the energies of the
  // first half. The results differ from the quotients written out in their last bits only.
  static Waves waves(const Primitive& l, const Primitive& r, const Gas& gas) {
    const double g = gas.gamma, gm1 = g - 1.0, igm1 = 1.0 / gm1;
    const double El = l.p * igm1 + 0.5 * l.rho * (l.u * l.u + l.v * l.v);
    const double Er = r.p * igm1 + 0.5 * r.rho * (r.u * r.u + r.v * r.v);
    // Roe averages (eq. 11.60)
    const double sl = std::sqrt(l.rho), sr = std::sqrt(r.rho), ss = sl + sr, slr = sl * sr;
    const double d = 1.0 / (slr * ss);
    const double isl = (sr * ss) * d, isr = (sl * ss) * d, w = slr * d;
    const double cl = std::sqrt(g * l.p) * isl, cr = std::sqrt(g * r.p) * isr;
    const double u = (sl * l.u + sr * r.u) * w, v = (sl * l.v + sr * r.v) * w;
    const double H = ((El + l.p) * isl + (Er + r.p) * isr) * w;
    const double q2 = u * u + v * v;
    const double c2 = gm1 * (H - 0.5 * q2), c = std::sqrt(c2), ic2 = 1.0 / c2, h2 = 0.5 * ic2;
    const double rho = slr;
    // wave strengths (eqs. 11.68-11.70)
    const double dr = r.rho - l.rho, du = r.u - l.u, dv = r.v - l.v, dp = r.p - l.p;
    return {u,
            v,
            H,
            c,
            (dp - rho * c * du) * h2,
            dr - dp * ic2,
            rho * dv,
            (dp + rho * c * du) * h2,
            El,
            Er,
            l.u - cl,
            r.u + cr};
  }

  // Roe's flux from the first half. `holds`: positive where the linearisation's two intermediate
  // states are physical (the least of their rho and c^2); where it is not, the face's flux is
  // fallback()'s (the solver's face loops make only those faces again; from_waves without
  // `holds` does it face by face). A double, not a bool, so that the loops flag a block with a
  // min-reduction: a bool's or-reduction cost the step 10 % (docs/performance.md). The test is
  // holds <= 0: a NaN (from NaN data) keeps Roe's flux, NaN, which the update's check reports,
  // the same in the face loops, whose min-reduction may or may not carry a NaN.
  static Conserved from_waves(const Primitive& l, const Primitive& r, const Waves& k,
                              const Gas& gas, double& holds) {
    const double u = k.u, v = k.v, H = k.H, c = k.c, a1 = k.a1, a2 = k.a2, a3 = k.a3, a4 = k.a4;
    // Harten-Hyman: speeds on both sides of the acoustic waves, from Roe's intermediate states
    const double r1 = l.rho + a1, m1 = l.rho * l.u + a1 * (u - c), n1 = l.rho * l.v + a1 * v;
    const double E1 = k.El + a1 * (H - u * c);
    double holds1 = 1, holds4 = 1;
    const double lam1_plus = roe_detail::state_speed(r1, m1, n1, E1, -1.0, gas, holds1);
    const double r4 = r.rho - a4, m4 = r.rho * r.u - a4 * (u + c), n4 = r.rho * r.v - a4 * v;
    const double E4 = k.Er - a4 * (H + u * c);
    const double lam4_minus = roe_detail::state_speed(r4, m4, n4, E4, 1.0, gas, holds4);
    const double l1 = roe_detail::fixed_abs(u - c, k.lam1_minus, lam1_plus);
    const double l2 = std::abs(u);
    const double l4 = roe_detail::fixed_abs(u + c, lam4_minus, k.lam4_plus);
    // F = (F_L + F_R)/2 - (1/2) sum |lambda_k| a_k K_k (eq. 11.29)
    const double b1 = l1 * a1, b2 = l2 * a2, b3 = l2 * a3, b4 = l4 * a4;
    const Conserved fl = roe_detail::flux_of(l, k.El), fr = roe_detail::flux_of(r, k.Er);
    // grouped in mirror pairs (b1 <-> -b4 under x -> -x) so that, without FMA contraction, the
    // flux is bitwise mirror-symmetric
    const double s14 = b1 + b4, d41 = b4 - b1, sum = s14 + b2;
    const Conserved d{sum, sum * u + d41 * c, sum * v + b3,
                      (s14 * H + d41 * (u * c)) + (b2 * (0.5 * (u * u + v * v)) + b3 * v)};
    holds = std::min(holds1, holds4);
    return 0.5 * (fl + fr - d);
  }

  // HLLE (Einfeldt 1988), the flux where Roe's linearisation is not physical: with the speeds
  // S_L = min(u_L - c_L, u~ - c~) and S_R = max(u_R + c_R, u~ + c~), bounded by 0 (b_L = min(S_L,
  // 0), b_R = max(S_R, 0)), F = (b_R F_L - b_L F_R + b_L b_R (U_R - U_L)) / (b_R - b_L)
  // (Toro eq. 10.21). Positively conservative (Einfeldt et al. 1991), where Roe's flux is not.
  static Conserved fallback(const Primitive& l, const Primitive& r, const Waves& k,
                            const Gas& /*gas*/) {
    const Conserved fl = roe_detail::flux_of(l, k.El), fr = roe_detail::flux_of(r, k.Er);
    const double bl = std::min(std::min(k.lam1_minus, k.u - k.c), 0.0);
    const double br = std::max(std::max(k.lam4_plus, k.u + k.c), 0.0);
    const double bb = bl * br, iw = 1.0 / std::max(br - bl, 1e-300);
    const auto one = [&](double f_l, double f_r, double q_l, double q_r) {
      return ((br * f_l - bl * f_r) + bb * (q_r - q_l)) * iw;
    };
    return {one(fl.rho, fr.rho, l.rho, r.rho), one(fl.mu, fr.mu, l.rho * l.u, r.rho * r.u),
            one(fl.mv, fr.mv, l.rho * l.v, r.rho * r.v), one(fl.E, fr.E, k.El, k.Er)};
  }

  // Roe's flux, or HLLE where the linearisation is not physical.
  static Conserved from_waves(const Primitive& l, const Primitive& r, const Waves& k,
                              const Gas& gas) {
    double holds = 1;
    const Conserved f = from_waves(l, r, k, gas, holds);
    return holds <= 0.0 ? fallback(l, r, k, gas) : f;
  }

  Conserved operator()(const Primitive& l, const Primitive& r, const Gas& gas) const {
    return from_waves(l, r, waves(l, r, gas), gas);
  }
};

}  // namespace thinfsi::fluid
