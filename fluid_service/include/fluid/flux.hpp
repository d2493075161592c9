// Numerical fluxes: small functors with one signature. A flux is a struct
//
//   struct MyFlux {
//     static constexpr std::string_view name = "my";  // as written in case files
//     static constexpr bool resolves_contacts = true;  // a stationary contact stays exact
//     Conserved operator()(const Primitive& left, const Primitive& right, const Gas& gas) const;
//   };
//
// written once for the x direction: `u` is the face-normal velocity, `v` the tangential one. The
// solver rotates y-faces with swap_uv() before and after the call. Every functor is inline and
// branch-light so that the row sweeps of the solver vectorise. The list of fluxes, from which the
// names, the parsing and the run-time choice derive, is fluid/fluxes.hpp: a new flux is its own
// header and one line there.
//
// The functors return no wave speed: the time step comes from the cell states
// (Solver::stable_dt, the sum form of the CFL condition over |u| + c and |v| + c of each cell,
// docs/method.md section 1), which a largest speed per face does not give, and a dt taken from
// face speeds would change every run.
#pragma once

#include <concepts>
#include <string_view>

#include "fluid/gas.hpp"

namespace thinfsi::fluid {

template <class F>
concept NumericalFlux = requires(const F f, const Primitive& w, const Gas& gas) {
  { F::name } -> std::convertible_to<std::string_view>;
  { F::resolves_contacts } -> std::convertible_to<bool>;
  { f(w, w, gas) } -> std::same_as<Conserved>;
};

// One of the fluxes of fluid/fluxes.hpp, by its place in the list; flux_kind<F> names one,
// parse_flux_kind() reads one.
enum class FluxKind : unsigned char {};

}  // namespace thinfsi::fluid