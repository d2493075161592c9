// Pullin's equilibrium flux method (EFM; D. I. Pullin, J. Comput. Phys. 34, 1980): kinetic
// flux-vector splitting. The flux through an x face is the flux of molecules crossing it, those
// with c_x > 0 drawn from the left equilibrium (Maxwellian) and those with c_x < 0 from the right:
//   F = F+(W_L) + F-(W_R).
// For a Maxwellian of density rho, velocity u and RT = p / rho, with s = u / sqrt(2 RT),
//   W± = (1 ± erf(s)) / 2,   D± = ± sqrt(RT / (2 pi)) exp(-s^2),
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
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace thinfsi::fluid {

namespace efm_detail {

// The flux is evaluated in the solver's row loops; std::erfc and std::exp are library calls that
// stop g++ from vectorising those loops, so both are written out here (branch-free, pure
// arithmetic). Accuracy (checked against the library in test_fluxes.cpp): exp to a few ulp,
// erf to 4e-15 absolute. Consistency F+(W) + F-(W) = F(W) and mirror symmetry do not depend on
// it: erf is evaluated as an odd function, so W+ + W- = 1 and D+ + D- = 0 hold exactly.

// exp(x) for x <= 0 (clamped below at -700, where exp is 1e-304): x = k ln2 + r with
// |r| <= ln2 / 2 (Cody-Waite: ln2 split so that k * kLn2Hi is exact), exp(r) by its Taylor series
// to r^13 / 13! (truncation error below 5e-18 relative), 2^k built in the exponent bits.
inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0x1.62e42p-1;            // 0.6931467056274414, 21 bits
  constexpr double kLn2Lo = 4.7493250390316726e-07;  // ln2 - kLn2Hi
  constexpr double kShift = 0x1.8p52;                // adding it rounds to an integer
  x = std::max(x, -700.0);
  const double big = x * kLog2e + kShift;
  const double k = big - kShift;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double q = 1.0 / 6227020800.0;  // 1/13!
  constexpr double kInvFact[13] = {1.0 / 479001600.0,
                                   1.0 / 39916800.0,
                                   1.0 / 3628800.0,
                                   1.0 / 362880.0,
                                   1.0 / 40320.0,
                                   1.0 / 5040.0,
                                   1.0 / 720.0,
                                   1.0 / 120.0,
                                   1.0 / 24.0,
                                   1.0 / 6.0,
                                   0.5,
                                   1.0,
                                   1.0};
#pragma GCC unroll 16
  for (double c : kInvFact)
    q = q * r + c;  // (unrolled, so that the caller's loop vectorises)
  const std::int64_t n = std::bit_cast<std::int64_t>(big) - std::bit_cast<std::int64_t>(kShift);
  return q * std::bit_cast<double>((n + 1023) << 52);
}

// erfcx(a) = exp(a^2) erfc(a) for a >= 0: a Chebyshev series in t = (a - 3) / (a + 3), which maps
// [0, inf) onto [-1, 1) (after Schonfelder 1978; the coefficients were fitted here, 24 terms, c0
// adjusted so that erfcx(0) = 1), summed by Clenshaw's recurrence.
inline double erfcx_nonnegative(double a) {
  constexpr double kC[24] = {
      3.29862774753038823e-01,  -4.53661520537802010e-01, 1.60398340821562874e-01,
      -4.49081211511227624e-02, 9.64142865069560207e-03,  -1.44250807774430807e-03,
      1.00994367353700982e-04,  1.20850245345649030e-05,  -3.62542060280500236e-06,
      7.18681075155419543e-08,  8.91423585027632550e-08,  -7.42156636302082385e-09,
      -2.38933669590851542e-09, 3.06223391279145284e-10,  7.78894939218291645e-11,
      -1.09734741166805890e-11, -3.09141989590010000e-12, 3.52445940499328886e-13,
      1.39721176663961454e-13,  -8.05740601942399510e-15, -6.69472216465684438e-15,
      -7.84687881265035614e-17, 2.80038886180724320e-17,  2.16276694366033747e-16,
  };
  const double t = (a - 3.0) / (a + 3.0), t2 = 2.0 * t;
  double b1 = 0.0, b2 = 0.0;
#pragma GCC unroll 32
  for (int j = 23; j >= 1; --j) {
    const double b0 = t2 * b1 - b2 + kC[j];
    b2 = b1, b1 = b0;
  }
  return t * b1 - b2 + kC[0];
}

// erf(s) = sign(s) (1 - exp(-s^2) erfcx(|s|)), odd by construction; e = exp(-s^2) is passed in.
inline double erf_from(double s, double e) {
  return std::copysign(1.0 - e * erfcx_nonnegative(std::abs(s)), s);
}

// F+ (sign = +1) or F- (sign = -1) of one state.
inline Conserved half_flux(const Primitive& w, double sign, const Gas& gas) {
  const double rt = w.p / w.rho;
  const double s = w.u / std::sqrt(2.0 * rt);
  const double e = exp_nonpositive(-s * s);
  const double W = 0.5 * (1.0 + sign * erf_from(s, e));
  const double D = sign * std::sqrt(rt * (0.5 / std::numbers::pi)) * e;
  const double m1 = w.rho * (w.u * W + D);
  const double m2 = w.rho * ((w.u * w.u + rt) * W + w.u * D);
  const double m3 = w.rho * ((w.u * w.u + 3.0 * rt) * w.u * W + (w.u * w.u + 2.0 * rt) * D);
  const double e_other = 0.5 * w.v * w.v + rt / (gas.gamma - 1.0) - 0.5 * rt;
  return {m1, m2, w.v * m1, 0.5 * m3 + e_other * m1};
}

}  // namespace efm_detail

struct EfmFlux {
  static constexpr std::string_view name = "efm";
  static constexpr bool resolves_contacts = false;  // a kinetic splitting diffuses a contact
  Conserved operator()(const Primitive& left, const Primitive& right, const Gas& gas) const {
    return efm_detail::half_flux(left, 1.0, gas) + efm_detail::half_flux(right, -1.0, gas);
  }
};

}  // namespace thinfsi::fluid