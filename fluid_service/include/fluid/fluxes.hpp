// The registry of numerical fluxes: the one list from which the names in case files, the parsing,
// the run-time dispatch and the typed tests derive. A new flux is its own header (the contract is
// in fluid/flux.hpp) and one entry in Fluxes below.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "fluid/flux.hpp"
#include "fluid/flux_efm.hpp"
#include "fluid/flux_godunov.hpp"
#include "fluid/flux_hllc.hpp"
#include "fluid/flux_roe.hpp"

namespace thinfsi::fluid {

template <NumericalFlux... F>
struct FluxList {
  static constexpr std::size_t size = sizeof...(F);
  static constexpr std::array<std::string_view, size> names{F::name...};
};

// The fluxes, in the order of FluxKind.
using Fluxes = FluxList<EfmFlux, GodunovFlux, RoeFlux, HllcFlux>;

inline constexpr std::size_t kFluxCount = Fluxes::size;

namespace flux_detail {

template <class F, class... G>
consteval std::size_t index_of(FluxList<G...>) {
  std::size_t i = 0;
  ((std::is_same_v<F, G> ? false : (++i, true)) && ...);
  return i;
}

// Calls fn(G{}) for the G at position `kind` of the list, through a table of one function per
// flux: each instantiation of fn sees its flux as a type and inlines it.
template <class Fn, class... G>
decltype(auto) dispatch(FluxList<G...>, FluxKind kind, Fn& fn) {
  using R = std::invoke_result_t<Fn&, std::tuple_element_t<0, std::tuple<G...>>>;
  static constexpr R (*table[])(Fn&) = {+[](Fn& f) -> R { return f(G{}); }...};
  const auto i = static_cast<std::size_t>(kind);
  if (i >= sizeof...(G))
    throw std::invalid_argument("with_flux: FluxKind " + std::to_string(i) +
                                " is not in the registry (" + std::to_string(sizeof...(G)) +
                                " fluxes, fluid/fluxes.hpp)");
  return table[i](fn);
}

}  // namespace flux_detail

// The kind of flux F, e.g. flux_kind<RoeFlux>.
template <class F>
inline constexpr FluxKind flux_kind{[] {
  constexpr std::size_t i = flux_detail::index_of<F>(Fluxes{});
  static_assert(i < kFluxCount, "flux_kind<F>: F is not in the list Fluxes of fluid/fluxes.hpp");
  return static_cast<unsigned char>(i);
}()};

// Every kind, in the order of the list (for tests and benchmarks over all fluxes).
inline constexpr std::array<FluxKind, kFluxCount> kAllFluxKinds = [] {
  std::array<FluxKind, kFluxCount> k{};
  for (std::size_t i = 0; i < kFluxCount; ++i)
    k[i] = static_cast<FluxKind>(i);
  return k;
}();

// The case-file name of a kind ("roe"); throws std::invalid_argument for a value outside the list.
std::string_view flux_name(FluxKind kind);
// The kind named `name`; throws std::invalid_argument naming `name` and the accepted names.
FluxKind parse_flux_kind(std::string_view name);
// The accepted names, "efm, godunov, roe, hllc".
std::string flux_names();

// Run-time choice of the flux functor: calls fn(FluxFunctor{}) with the functor of `kind` and
// returns what it returns, so kernels are compiled once per flux with the flux inlined.
template <class Fn>
decltype(auto) with_flux(FluxKind kind, Fn&& fn) {
  return flux_detail::dispatch(Fluxes{}, kind, fn);
}

}  // namespace thinfsi::fluid