// Godunov's flux: the Euler flux of the exact Riemann solution on the face, F = f(W(0))
// (Toro section 6.2, eq. 6.22), with the solver of exact_riemann.hpp (Newton from Toro's adaptive
// initial guess). Data that generate vacuum take the exact vacuum solution (Toro 4.6) instead of
// throwing. max_speed is the largest |speed| of the exact waves (shock speed, fan head or tail).
#pragma once

#include <algorithm>
#include <cmath>

#include "fluid/exact_riemann.hpp"
#include "fluid/flux.hpp"
#include "fluid/gas.hpp"

namespace fluid {

struct GodunovFlux {
  FluxResult operator()(const Primitive& left, const Primitive& right, const Gas& gas) const {
    if (left.rho == right.rho && left.u == right.u && left.p == right.p) {
      // no wave, at most a shear carried at speed u: W(0) is upwind (left if u >= 0, as sample())
      const Primitive w{left.rho, left.u, left.u >= 0.0 ? left.v : right.v, left.p};
      return {physical_flux(w, gas), std::abs(left.u) + gas.sound_speed(left.rho, left.p)};
    }
    const RiemannSolution sol = solve_riemann(left, right, gas);
    return {physical_flux(sol.sample(0.0, gas), gas), sol.max_abs_speed(gas)};
  }
};

}  // namespace fluid
