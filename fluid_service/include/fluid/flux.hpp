// Numerical fluxes: small functors with one signature (STYLE.md, point 3).
//
//   FluxResult operator()(const Primitive& left, const Primitive& right, const Gas& gas) const;
//
// written once for the x direction: `u` is the face-normal velocity, `v` the tangential one. The
// solver rotates y-faces with swap_uv() before and after the call. `max_speed` is the largest
// signal speed |lambda| seen at the face (for the CFL limit). Every functor is inline and
// branch-light so that the row sweeps of the solver vectorise.
#pragma once

#include <string_view>

#include "fluid/gas.hpp"

namespace fluid {

struct FluxResult {
  Conserved flux;
  double max_speed = 0;
};

enum class FluxKind { kEfm, kGodunov, kRoe, kHllc };

// "efm", "godunov", "roe", "hllc"; throws std::invalid_argument naming the accepted names.
FluxKind parse_flux_kind(std::string_view name);
std::string_view flux_name(FluxKind kind);

}  // namespace fluid
