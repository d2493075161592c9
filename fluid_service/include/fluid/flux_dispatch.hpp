// Run-time choice of the flux functor: calls f(FluxFunctor{}) with the functor of `kind`, so
// kernels are compiled once per flux with the flux inlined.
#pragma once

#include <stdexcept>

#include "fluid/flux.hpp"
#include "fluid/flux_efm.hpp"
#include "fluid/flux_godunov.hpp"
#include "fluid/flux_hllc.hpp"
#include "fluid/flux_roe.hpp"

namespace fluid {

template <class F>
decltype(auto) with_flux(FluxKind kind, F&& f) {
  switch (kind) {
    case FluxKind::kEfm:
      return f(EfmFlux{});
    case FluxKind::kGodunov:
      return f(GodunovFlux{});
    case FluxKind::kRoe:
      return f(RoeFlux{});
    case FluxKind::kHllc:
      return f(HllcFlux{});
  }
  throw std::invalid_argument("unknown flux kind");
}

}  // namespace fluid
