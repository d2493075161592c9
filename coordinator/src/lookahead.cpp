// How the explicit staggered scheme's requests go on the wire: grouped into fewer round trips by
// the protocol extensions a service offers (docs/protocol.md section 5), and the lookahead, which
// sends a step's requests during the step before when the run goes straight on
// (ExplicitStaggered::step). Neither changes a bit of the results.
#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "coordinator/explicit_staggered.hpp"

namespace thinfsi::coordinator {

void ExplicitStaggered::post_interface(const InterfaceState& rod,
                                       const InterfaceGeometry& geometry) {
  if (pipelined_) {
    fluid_.post_set_interface(geometry, pressure_query(rod));
  } else {
    fluid_.post_set_interface(geometry);
    fluid_.post_pressures(pressure_query(rod));
  }
}

coupling::Pressures ExplicitStaggered::finish_interface() {
  if (!pipelined_) fluid_.finish_set_interface();
  return fluid_.finish_pressures();
}

void ExplicitStaggered::post_advance_ahead(double bound, double t_next, double hold_tolerance) {
  coupling::Advance a{.dt = bound, .time = t_next, .step = steps_ + 1, .cfl_bounded = true};
  a.skip_below_residual = hold_tolerance;
  fluid_.post_advance(std::move(a));
  ahead_advance_ = true;
}

void ExplicitStaggered::post_structure_advance(const coupling::Pressures& load, double dt) {
  if (load_with_advance_) {
    structure_.post_advance(
        coupling::Advance{.dt = dt, .time = time_, .step = steps_, .load = load});
  } else {
    structure_.post_set_pressures(load);
    structure_.post_advance(dt, time_, steps_);
  }
}

coupling::Advanced ExplicitStaggered::finish_structure_advance() {
  if (!load_with_advance_) structure_.finish_set_pressures();
  return structure_.finish_advance();
}

// Step 3 of Algorithm 1 once the fluid's ADVANCE is on its way (behind its SET_INTERFACE): takes
// the load, sends the structure its load and ADVANCE, and waits for both advances, which run at
// the same time. Returns the structure's reply; the fluid's goes to `fluid_step`. With `next`,
// the structure's reply (the short step) is taken first and the next step's requests, with the
// rod at t_n+1, go to the fluid at once, to queue behind its ADVANCE. The caller abandons the
// outstanding replies if this throws.
coupling::Advanced ExplicitStaggered::advance_together(std::optional<coupling::Pressures>& load,
                                                       double dt,
                                                       const std::optional<NextStep>& next,
                                                       double t_next,
                                                       coupling::StepInfo& fluid_step) {
  if (!load) load = finish_interface();
  post_structure_advance(*load, dt);
  if (next) {
    coupling::Advanced rod = finish_structure_advance();
    post_interface(*rod.interface, rod.interface->geometry);
    ahead_ = Ahead::coupled;
    ahead_t_stop_ = next->t_stop;
    const double bound = std::min({boundary_dt(rod.interface->geometry, dx_, dy_),
                                   rod.interface->dt_limit, next->t_stop - t_next});
    if (pipelined_ && bound > 0.0) post_advance_ahead(bound, t_next, 0.0);
    fluid_step = fluid_.finish_advance();
    return rod;
  }
  const std::array<coupling::Connection*, 2> both{&fluid_.connection(), &structure_.connection()};
  coupling::await_replies(
      both, std::max(fluid_.options().advance_timeout, structure_.options().advance_timeout));
  coupling::Advanced rod = finish_structure_advance();
  fluid_step = fluid_.finish_advance();
  return rod;
}

// The next held step's SET_INTERFACE and REQUEST_PRESSURE (the same held rod) go with this held
// step's ADVANCE, and to a "pipelined_step" fluid the next ADVANCE too, bounded by t_stop, which
// the fluid skips once this step's residual is below the hold's tolerance.
void ExplicitStaggered::post_held_step_ahead(const InterfaceGeometry& held, const NextStep& next,
                                             double t_next) {
  post_interface(interface_, held);
  ahead_ = Ahead::held;
  ahead_t_stop_ = next.t_stop;
  const double bound = next.t_stop - t_next;
  if (pipelined_ && bound > 0.0) post_advance_ahead(bound, t_next, next.hold_tolerance);
}

void ExplicitStaggered::abandon() noexcept {
  fluid_.abandon_outstanding();
  structure_.abandon_outstanding();
  ahead_ = Ahead::none;
  ahead_advance_ = false;
}

void ExplicitStaggered::settle() {
  if (ahead_ == Ahead::coupled) {
    throw std::logic_error(
        "ExplicitStaggered: the next coupled step's requests were sent ahead; take that step "
        "before any "
        "other request (NextStepFollows said it would follow)");
  }
  if (ahead_ == Ahead::none) return;
  try {
    finish_interface();
    if (ahead_advance_ && !fluid_.finish_advance().skipped) {
      throw std::logic_error(
          "ExplicitStaggered: the fluid took the held step sent ahead (its residual was not below "
          "the "
          "hold's tolerance); the run must take that step with held_step() before settle()");
    }
  } catch (...) {
    abandon();
    throw;
  }
  ahead_ = Ahead::none;
  ahead_advance_ = false;
}

bool ExplicitStaggered::sent_ahead(Ahead phase, double t_stop, const char* caller) {
  if (ahead_ != Ahead::none && ahead_ != phase) settle();  // a held step's: taken; coupled: throws
  if (ahead_ != phase) return false;
  if (ahead_advance_ && t_stop != ahead_t_stop_) {
    throw std::logic_error(std::string(caller) + ": the step sent ahead was bounded by t_stop = " +
                           std::to_string(ahead_t_stop_) +
                           ", this call gives t_stop = " + std::to_string(t_stop));
  }
  return true;
}

}  // namespace thinfsi::coordinator
