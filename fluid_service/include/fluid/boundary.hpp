// Domain boundary conditions, one per side (docs/method.md section 1).
#pragma once

#include "fluid/gas.hpp"
#include "fluid/grid.hpp"

namespace thinfsi::fluid {

enum class BcKind {
  kInflow,    // supersonic inflow: the halo holds a fixed state
  kOutflow,   // zeroth-order extrapolation
  kWall,      // reflecting (slip) wall: mirror the state, flip the normal velocity
  kPeriodic,  // the opposite side's interior cells
};

struct SideBc {
  BcKind kind = BcKind::kOutflow;
  Primitive inflow;  // used by kInflow only
};

struct Boundaries {
  SideBc left, right, bottom, top;  // x = x0, x = x0 + nx dx, y = y0, y = y0 + ny dy
};

// Fills the halo of a conserved field from its interior. Periodic sides must come in pairs;
// throws std::invalid_argument if one periodic side has a non-periodic partner.
void fill_halo(const Boundaries& bc, const Gas& gas, Field4& U);
void check_boundaries(const Boundaries& bc);

}  // namespace thinfsi::fluid