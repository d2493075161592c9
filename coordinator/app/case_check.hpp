// The whole coupled case checked before anything starts: the coordinator's own keys, the fluid
// part and the rod part by the very functions the services use to read them (fluid_app,
// rod_app), and the memory of fluid and rod together. `coordinator --describe` (which the
// launcher runs first) and every coordinator run call it, so a bad value stops with exit status 2
// and no process started.
#pragma once

#include <optional>
#include <string>

#include "coordinator/implicit_scheme.hpp"

namespace thinfsi {
class CoupledCase;
}

namespace thinfsi::coordinator {

// Throws thinfsi::common::CaseError("origin: invalid case:" and one line per problem: the key, the
// value and what is allowed). `available_memory` in bytes; empty: read it from the system.
// `fluid_here` false: the fluid runs on other hosts (its ranks check what each stores there), so
// the memory counted on this host is the rods' and the interface's only.
void check_coupled_case(const thinfsi::CoupledCase& c, const std::string& origin,
                        std::optional<double> available_memory = std::nullopt,
                        bool fluid_here = true);

// The case's coupling block: empty for the explicit staggered scheme (no block, or scheme
// "explicit"), else the implicit scheme's options with the defaults filled in. Unchecked (the
// check above reports bad values).
std::optional<ImplicitOptions> implicit_options(const thinfsi::CoupledCase& c);

// Empty when `out` can be the output folder (it exists and takes a new file, or it can be
// created); else what is wrong with it and the fix. Creates nothing that stays.
std::string output_folder_problem(const std::string& out);

}  // namespace thinfsi::coordinator
