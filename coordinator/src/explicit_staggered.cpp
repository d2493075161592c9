// The explicit staggered scheme (explicit_staggered.hpp): docs/method.md section 0, the paper's
// Algorithm 1.
#include "coordinator/explicit_staggered.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "coupling/errors.hpp"

namespace thinfsi::coordinator {

using Clock = std::chrono::steady_clock;

ExplicitStaggered::ExplicitStaggered(FluidPeer& fluid, StructurePeer& structure)
    : fluid_(fluid), structure_(structure) {}

void ExplicitStaggered::start() {
  fluid_.hello();
  structure_.hello();
  dx_ = fluid_.grid().dx;
  dy_ = fluid_.grid().dy;
  if (!(dx_ > 0.0) || !(dy_ > 0.0)) {
    throw std::runtime_error(fluid_.name() + " offers a grid with dx = " + std::to_string(dx_) +
                             ", dy = " + std::to_string(dy_) + "; both must be > 0");
  }
  interface_ = structure_.interface();
  middle0_ = middle_point(interface_.geometry);
  pipelined_ = extensions_ && fluid_.offers(coupling::kPipelinedStep);
  load_with_advance_ = extensions_ && structure_.offers(coupling::kAdvanceWithPressures);
}

StepRecord ExplicitStaggered::step(double t_stop, const NextStepFollows& next_follows) {
  const bool posted = sent_ahead(Ahead::coupled, t_stop, "ExplicitStaggered::step");
  const bool advance_posted = posted && ahead_advance_;
  const auto start = posted ? last_end_ : Clock::now();
  const coupling::CallStats f0 = fluid_.stats(), s0 = structure_.stats();
  StepRecord r;
  coupling::StepInfo fluid_step;
  coupling::Advanced rod;
  std::optional<coupling::Pressures> load;
  double t_next = 0.0;
  try {
    // 1. Boundary conditions from the solution at t_n: the fluid builds its level set and ghost
    //    band around the rod and samples the pressure on both faces, the structure's load for
    //    the step (sent by the step before when it looked ahead).
    if (!posted) post_interface(interface_, interface_.geometry);
    ahead_ = Ahead::none;
    ahead_advance_ = false;
    if (!(dt_fluid_ > 0.0)) {   // dt_CFL of U^n unknown (first step, restart, or a fluid that
      fluid_.post_stable_dt();  // does not report it with ADVANCE): ask, in the same round trip
      load = finish_interface();
      dt_fluid_ = fluid_.finish_stable_dt();
    }

    // 2. Time step: dt = min(dt_CFL, dt_b = min(dx, dy) / max |v_S|), never past t_stop.
    r.dt_fluid = dt_fluid_;
    r.dt_b = boundary_dt(interface_.geometry, dx_, dy_);
    r.dt_structure = interface_.dt_limit;
    const TimeStep ts = choose_dt(r.dt_fluid, r.dt_b, r.dt_structure, time_, t_stop);
    r.dt = ts.dt, r.limiter = ts.limiter;

    // 3. Advance: the fluid's ADVANCE goes at once (it queues behind the pressure request, so the
    //    fluid never waits for the coordinator; a pipelined fluid has it already), the structure's
    //    as soon as its load is back; the two run at the same time. The rod's new position is the
    //    interface of the next step.
    if (!advance_posted) fluid_.post_advance(r.dt, time_, steps_);
    t_next = next_time(time_, r.dt, t_stop);
    const std::optional<NextStep> next =
        next_follows ? next_follows(t_next) : std::optional<NextStep>{};
    rod = advance_together(load, r.dt, next, t_next, fluid_step);
    check_fluid_step(fluid_step, r.dt);
  } catch (...) {
    abandon();
    throw;
  }
  dt_fluid_ = fluid_step.stable_dt;  // dt_CFL of U^{n+1}, or 0: ask next time
  const Load force = integrate_load(interface_.quadrature, *load);
  r.fx = force.fx, r.fy = force.fy;
  r.iterations = rod.step.iterations;
  r.totals = fluid_step.totals, r.boundary_flux = fluid_step.boundary_flux;
  interface_ = std::move(*rod.interface);
  time_ = t_next;
  ++steps_;

  r.step = steps_;
  r.time = time_;
  r.max_speed = max_speed(interface_.geometry);
  const std::array<double, 2> middle = middle_point(interface_.geometry);
  r.deflection_x = middle[0] - middle0_[0], r.deflection_y = middle[1] - middle0_[1];
  r.residual = fluid_step.residual;
  r.energies = rod.energies.value_or(coupling::Energies{});
  time_step(r, start, f0, s0);
  return r;
}

// The step's wall time from `start`, and the part of it outside the solvers: the fluid's and the
// structure's ADVANCE run at the same time, so only the longer of the two counts.
void ExplicitStaggered::time_step(StepRecord& r, Clock::time_point start,
                                  const coupling::CallStats& fluid0,
                                  const coupling::CallStats& structure0) {
  last_end_ = Clock::now();
  r.step_seconds = std::chrono::duration<double>(last_end_ - start).count();
  const double fluid_advance = fluid_.stats().last_service_seconds;
  const double rod_advance = structure_.stats().last_service_seconds;
  const double in_solvers =
      (fluid_.stats().service_seconds - fluid0.service_seconds - fluid_advance) +
      (structure_.stats().service_seconds - structure0.service_seconds - rod_advance) +
      std::max(fluid_advance, rod_advance);
  r.messaging_seconds = std::max(0.0, r.step_seconds - in_solvers);
}

StepRecord ExplicitStaggered::held_step(double t_stop, double t_held,
                                        const NextStepFollows& next_follows) {
  const bool posted = sent_ahead(Ahead::held, t_stop, "ExplicitStaggered::held_step");
  const bool advance_posted = posted && ahead_advance_;
  const auto start = posted ? last_end_ : Clock::now();
  const double service0 = fluid_.stats().service_seconds;
  StepRecord r;
  InterfaceGeometry held = interface_.geometry;
  std::fill(held.velocities.begin(), held.velocities.end(), 0.0);  // held: at rest
  coupling::StepInfo s;
  try {
    // One round trip: SET_INTERFACE with REQUEST_PRESSURE (the load the held rod carries, for the
    // history) and ADVANCE together (dt_CFL came with the last reply), and with them the next
    // held step's requests when one follows.
    if (!posted) post_interface(interface_, held);
    ahead_ = Ahead::none;
    ahead_advance_ = false;
    const bool ask = !(dt_fluid_ > 0.0);
    std::optional<coupling::Pressures> load;
    if (ask) {
      fluid_.post_stable_dt();
      load = finish_interface();
      dt_fluid_ = fluid_.finish_stable_dt();
    }
    r.dt_fluid = dt_fluid_;
    r.dt_b = r.dt_structure = coupling::kInfinity;
    const TimeStep ts = choose_dt(r.dt_fluid, r.dt_b, r.dt_structure, t_held, t_stop);
    r.dt = ts.dt, r.limiter = ts.limiter;
    if (!advance_posted) fluid_.post_advance(r.dt, t_held, 0);
    const double t_next = t_held + r.dt;
    const std::optional<NextStep> next =
        next_follows ? next_follows(t_next) : std::optional<NextStep>{};
    if (next) post_held_step_ahead(held, *next, t_next);
    if (!ask) load = finish_interface();
    s = fluid_.finish_advance();
    check_fluid_step(s, r.dt);
    const Load force = integrate_load(interface_.quadrature, *load);
    r.fx = force.fx, r.fy = force.fy;
  } catch (...) {
    abandon();
    throw;
  }
  dt_fluid_ = s.stable_dt;
  r.totals = s.totals, r.boundary_flux = s.boundary_flux;
  r.step = s.step;
  r.time = t_held + r.dt;
  r.residual = s.residual;
  last_end_ = Clock::now();
  r.step_seconds = std::chrono::duration<double>(last_end_ - start).count();
  r.messaging_seconds = std::max(0.0, r.step_seconds - (fluid_.stats().service_seconds - service0));
  return r;
}

void ExplicitStaggered::check_fluid_step(const coupling::StepInfo& s, double dt) const {
  auto violation = [&](const std::string& what) {
    throw coupling::ProtocolViolation(coupling::ErrorInfo{
        .code = coupling::ErrorCode::protocol_violation,
        .message =
            fluid_.name() + " answering ADVANCE at t = " + std::to_string(time_) + ": " + what,
        .origin = fluid_.name()});
  };
  if (s.skipped) violation("it skipped a step that the run takes (skip_below_residual)");
  if (s.dt != 0.0 && s.dt != dt) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "it took dt = %.17g, the coordinator's step is dt = %.17g", s.dt,
                  dt);
    violation(buf);
  }
  if (pipelined_ && !(s.stable_dt > 0.0)) {
    violation(
        "it offers \"pipelined_step\" but sent no dt_CFL (Advanced.stable_dt) with its reply; the "
        "bounded ADVANCE needs it");
  }
}

void ExplicitStaggered::checkpoint(const std::string& prefix) {
  settle();
  fluid_.checkpoint(prefix + ".fluid");
  structure_.checkpoint(prefix + ".structure");
}

void ExplicitStaggered::restore(const std::string& prefix) {
  settle();
  dt_fluid_ = fluid_.restore(prefix + ".fluid").stable_dt;
  coupling::Advanced rod = structure_.restore(prefix + ".structure");
  interface_ = std::move(*rod.interface);
  time_ = rod.step.time;
  steps_ = rod.step.step;
}

}  // namespace thinfsi::coordinator
