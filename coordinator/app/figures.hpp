// The figures a run reports in summary.json: the load on the structure from the face pressures
// at its quadrature points, and for the plate case the exact oblique-shock / Prandtl-Meyer values
// beside the computed ones (docs/method.md 4.1).
#pragma once

#include <string>

#include "common/json_file.hpp"
#include "coordinator/coupled_step.hpp"
#include "coupling/messages.hpp"

namespace thinfsi::coordinator {

struct PlateFigures {
  double alpha_deg = 0, mach = 0;
  double lift = 0, lift_exact = 0, lift_error_percent = 0;  // force / (gamma p_inf c)
  double p_windward = 0, p_windward_exact = 0;              // plateau pressures / p_inf
  double p_leeward = 0, p_leeward_exact = 0;
};

// The plate's figures from its quadrature, the face pressures and the free stream; plateau
// pressures are averaged over the middle half of the chord. The windward face is the - face for
// a plate from its leading edge (node 0) to its trailing edge, nose up.
PlateFigures plate_figures(const coupling::InterfaceState& plate, const coupling::Pressures& p,
                           double rho_inf, double u_inf, double p_inf, double gamma);

// The figures as summary.json's "plate" object (a NaN, e.g. no face point in the middle half,
// is written as null).
thinfsi::common::Json plate_figures_json(const PlateFigures& f);

}  // namespace thinfsi::coordinator
