// Names of the numerical fluxes of the registry (fluxes.hpp), as written in case files and on
// command lines.
#include "fluid/fluxes.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace thinfsi::fluid {

std::string_view flux_name(FluxKind kind) {
  const auto i = static_cast<std::size_t>(kind);
  if (i >= kFluxCount)
    throw std::invalid_argument("flux_name: FluxKind " + std::to_string(i) +
                                " is not in the registry (" + std::to_string(kFluxCount) +
                                " fluxes, fluid/fluxes.hpp)");
  return Fluxes::names[i];
}

FluxKind parse_flux_kind(std::string_view name) {
  for (std::size_t i = 0; i < kFluxCount; ++i)
    if (Fluxes::names[i] == name) return static_cast<FluxKind>(i);
  throw std::invalid_argument("unknown numerical flux '" + std::string(name) +
                              "'; accepted names: " + flux_names());
}

std::string flux_names() {
  std::string s;
  for (std::string_view n : Fluxes::names)
    (s += s.empty() ? "" : ", ") += n;
  return s;
}

}  // namespace thinfsi::fluid