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
//
// Two halves. A flux whose work is one long chain of dependent divisions and square roots may
// also offer it in two halves, `static Waves waves(left, right, gas)` and `static Conserved
// from_waves(left, right, waves, gas)`, with operator() the one after the other; `Waves` says how
// it is kept in `Waves::kRows` scratch rows (store, load). The solver's sweeps then run the
// halves as two loops over a block of faces: each loop's chain is half as long, and the CPU
// overlaps more faces of it (docs/performance.md "Where the time goes"). The operations are
// those of operator(), so the bits are too. RoeFlux (flux_roe.hpp) does. Such a flux may also
// have a fallback for some faces, `static Conserved from_waves(left, right, waves, gas, double&
// holds)` (holds <= 0 where its own flux does not hold) and `static Conserved fallback(left,
// right, waves, gas)`: the face loops then make again, with the fallback, the faces of a block
// with holds <= 0, as operator() does face by face (Roe's: HLLE where its linearisation is not
// physical).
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

// A flux that offers its two halves (above).
template <class F>
concept FluxInHalves = NumericalFlux<F> &&
    requires(const Primitive& w, const Gas& gas, const typename F::Waves& k, double* const* t) {
  { F::waves(w, w, gas) } -> std::same_as<typename F::Waves>;
  { F::from_waves(w, w, k, gas) } -> std::same_as<Conserved>;
  { F::Waves::kRows } -> std::convertible_to<int>;
  k.store(t, 0);
  { F::Waves::load(t, 0) } -> std::same_as<typename F::Waves>;
};

// One of the fluxes of fluid/fluxes.hpp, by its place in the list; flux_kind<F> names one,
// parse_flux_kind() reads one.
enum class FluxKind : unsigned char {};

}  // namespace thinfsi::fluid