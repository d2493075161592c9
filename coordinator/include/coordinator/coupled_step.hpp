// The coupled step under its former name: the explicit staggered scheme (explicit_staggered.hpp).
#pragma once

#include "coordinator/explicit_staggered.hpp"

namespace thinfsi::coordinator {

using CoupledRun = ExplicitStaggered;

}  // namespace thinfsi::coordinator
