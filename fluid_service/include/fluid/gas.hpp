// Perfect gas and the state vectors of the 2D Euler equations (docs/method.md section 1).
//
//   U = (rho, rho u, rho v, rho E),  p = (gamma - 1) rho e,  E = e + (u^2 + v^2) / 2.
#pragma once

#include <cmath>

namespace thinfsi::fluid {

struct Gas {
  double gamma = 1.4;

  double sound_speed(double rho, double p) const { return std::sqrt(gamma * p / rho); }
};

// Primitive state. In a flux functor u is the velocity normal to the face and v the tangential one.
struct Primitive {
  double rho = 0, u = 0, v = 0, p = 0;
};

// Conserved state (also used for fluxes and residuals).
struct Conserved {
  double rho = 0, mu = 0, mv = 0, E = 0;  // rho, rho u, rho v, rho E (total energy per volume)

  Conserved& operator+=(const Conserved& o) {
    rho += o.rho, mu += o.mu, mv += o.mv, E += o.E;
    return *this;
  }
  Conserved& operator-=(const Conserved& o) {
    rho -= o.rho, mu -= o.mu, mv -= o.mv, E -= o.E;
    return *this;
  }
  Conserved& operator*=(double s) {
    rho *= s, mu *= s, mv *= s, E *= s;
    return *this;
  }
  friend Conserved operator+(Conserved a, const Conserved& b) { return a += b; }
  friend Conserved operator-(Conserved a, const Conserved& b) { return a -= b; }
  friend Conserved operator*(double s, Conserved a) { return a *= s; }
};

inline Conserved to_conserved(const Primitive& w, const Gas& gas) {
  return {w.rho, w.rho * w.u, w.rho * w.v,
          w.p / (gas.gamma - 1) + 0.5 * w.rho * (w.u * w.u + w.v * w.v)};
}

inline Primitive to_primitive(const Conserved& q, const Gas& gas) {
  const double u = q.mu / q.rho, v = q.mv / q.rho;
  return {q.rho, u, v, (gas.gamma - 1) * (q.E - 0.5 * q.rho * (u * u + v * v))};
}

// The primitives as the solver's stages make them (one division, 1 / rho, where to_primitive
// divides twice; solver.cpp's to_primitive_row, the same bits): what the ghost fluid extrapolates
// from, so that its extrapolation from U and a stage's from the W of the same U agree bit for bit.
inline Primitive stage_primitive(const Conserved& q, double gamma_minus_1) {
  const double ir = 1.0 / q.rho, u = q.mu * ir, v = q.mv * ir;
  return {q.rho, u, v, gamma_minus_1 * (q.E - 0.5 * q.rho * (u * u + v * v))};
}

// Physical flux in the normal (x) direction: F = (rho u, rho u^2 + p, rho u v, (rho E + p) u).
inline Conserved physical_flux(const Primitive& w, const Gas& gas) {
  const double E = w.p / (gas.gamma - 1) + 0.5 * w.rho * (w.u * w.u + w.v * w.v);
  return {w.rho * w.u, w.rho * w.u * w.u + w.p, w.rho * w.u * w.v, (E + w.p) * w.u};
}

// Swap the roles of the two velocity components: the x-direction code serves y (Clawpack style).
inline Primitive swap_uv(Primitive w) {
  return {w.rho, w.v, w.u, w.p};
}
inline Conserved swap_uv(Conserved q) {
  return {q.rho, q.mv, q.mu, q.E};
}

}  // namespace thinfsi::fluid