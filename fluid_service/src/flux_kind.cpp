// Names of the numerical fluxes (flux.hpp), as written in case files and on command lines.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "fluid/flux.hpp"

namespace fluid {
namespace {

constexpr std::array<std::pair<std::string_view, FluxKind>, 4> kNames{{
    {"efm", FluxKind::kEfm},
    {"godunov", FluxKind::kGodunov},
    {"roe", FluxKind::kRoe},
    {"hllc", FluxKind::kHllc},
}};

}  // namespace

FluxKind parse_flux_kind(std::string_view name) {
  for (const auto& [n, kind] : kNames) {
    if (n == name) return kind;
  }
  throw std::invalid_argument("unknown numerical flux '" + std::string(name) +
                              "'; accepted names: efm, godunov, roe, hllc");
}

std::string_view flux_name(FluxKind kind) {
  for (const auto& [n, k] : kNames) {
    if (k == kind) return n;
  }
  throw std::invalid_argument("flux_name: invalid FluxKind value " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace fluid
