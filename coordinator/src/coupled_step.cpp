// The coupled step (docs/method.md section 0, the paper's Algorithm 1).
#include "coordinator/coupled_step.hpp"

#include "coupling/errors.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

namespace thinfsi::coordinator {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

std::array<double, 2> middle_point(const InterfaceGeometry& rod) {
  const std::size_t n = rod.points.size() / 2;
  if (n == 0) return {0.0, 0.0};
  return {rod.points[2 * (n / 2)], rod.points[2 * (n / 2) + 1]};
}

double max_speed(const InterfaceGeometry& rod) {
  double v2 = 0.0;
  for (std::size_t i = 0; i + 1 < rod.velocities.size(); i += 2) {
    v2 = std::max(
        v2, rod.velocities[i] * rod.velocities[i] + rod.velocities[i + 1] * rod.velocities[i + 1]);
  }
  return std::sqrt(v2);
}

double boundary_dt(const InterfaceGeometry& rod, double dx, double dy) {
  const double v = max_speed(rod);
  return v > 0.0 ? std::min(dx, dy) / v : cosim::kInfinity;
}

Load integrate_load(const cosim::Quadrature& q, const cosim::Pressures& p) {
  const std::size_t n = q.points.size() / 2;
  Load load;
  for (std::size_t k = 0; k < n; ++k) {
    double ds = 0;
    if (q.weights.size() == n) {
      ds = q.weights[k];
    } else {  // half the distance to each neighbour
      auto dist = [&](std::size_t a, std::size_t b) {
        return std::hypot(q.points[2 * a] - q.points[2 * b],
                          q.points[2 * a + 1] - q.points[2 * b + 1]);
      };
      if (k > 0) ds += 0.5 * dist(k, k - 1);
      if (k + 1 < n) ds += 0.5 * dist(k, k + 1);
    }
    const double dp = p.p_minus[k] - p.p_plus[k];
    load.fx += dp * q.normals[2 * k] * ds;
    load.fy += dp * q.normals[2 * k + 1] * ds;
  }
  return load;
}

cosim::PressureQuery pressure_query(const InterfaceState& rod) {
  const std::size_t n = rod.quadrature.points.size() / 2;
  return {rod.quadrature.points, rod.quadrature.normals,
          std::vector<double>(n, 0.5 * rod.geometry.thickness)};
}

const char* limiter_name(Limiter limiter) {
  switch (limiter) {
    case Limiter::fluid_cfl:
      return "fluid CFL";
    case Limiter::boundary:
      return "dt_b";
    case Limiter::structure:
      return "structure";
    case Limiter::output:
      return "output time";
  }
  return "?";
}

CoupledRun::CoupledRun(FluidPeer& fluid, StructurePeer& structure)
    : fluid_(fluid), structure_(structure) {}

void CoupledRun::start() {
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
  pipelined_ = extensions_ && fluid_.offers(cosim::kPipelinedStep);
  load_with_advance_ = extensions_ && structure_.offers(cosim::kAdvanceWithPressures);
}

void CoupledRun::post_interface(const InterfaceState& rod, const InterfaceGeometry& geometry) {
  if (pipelined_) {
    fluid_.post_set_interface(geometry, pressure_query(rod));
  } else {
    fluid_.post_set_interface(geometry);
    fluid_.post_pressures(pressure_query(rod));
  }
}

cosim::Pressures CoupledRun::finish_interface() {
  if (!pipelined_) fluid_.finish_set_interface();
  return fluid_.finish_pressures();
}

void CoupledRun::post_advance_ahead(double bound, double t_next, double hold_tolerance) {
  cosim::Advance a{.dt = bound, .time = t_next, .step = steps_ + 1, .cfl_bounded = true};
  a.skip_below_residual = hold_tolerance;
  fluid_.post_advance(std::move(a));
  ahead_advance_ = true;
}

void CoupledRun::post_structure_advance(const cosim::Pressures& load, double dt) {
  if (load_with_advance_) {
    structure_.post_advance(cosim::Advance{.dt = dt, .time = time_, .step = steps_, .load = load});
  } else {
    structure_.post_set_pressures(load);
    structure_.post_advance(dt, time_, steps_);
  }
}

cosim::Advanced CoupledRun::finish_structure_advance() {
  if (!load_with_advance_) structure_.finish_set_pressures();
  return structure_.finish_advance();
}

void CoupledRun::check_fluid_step(const cosim::StepInfo& s, double dt) const {
  auto violation = [&](const std::string& what) {
    throw cosim::ProtocolViolation(cosim::ErrorInfo{
        .code = cosim::ErrorCode::protocol_violation,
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

// Step 3 of Algorithm 1 once the fluid's ADVANCE is on its way (behind its SET_INTERFACE): takes
// the load, sends the structure its load and ADVANCE, and waits for both advances, which run at
// the same time. Returns the structure's reply; the fluid's goes to `fluid_step`. With `next`,
// the structure's reply (the short step) is taken first and the next step's requests, with the
// rod at t_n+1, go to the fluid at once, to queue behind its ADVANCE. The caller abandons the
// outstanding replies if this throws.
cosim::Advanced CoupledRun::advance_together(std::optional<cosim::Pressures>& load, double dt,
                                             const std::optional<NextStep>& next, double t_next,
                                             cosim::StepInfo& fluid_step) {
  if (!load) load = finish_interface();
  post_structure_advance(*load, dt);
  if (next) {
    cosim::Advanced rod = finish_structure_advance();
    post_interface(*rod.interface, rod.interface->geometry);
    ahead_ = Ahead::coupled;
    ahead_t_stop_ = next->t_stop;
    const double bound = std::min({boundary_dt(rod.interface->geometry, dx_, dy_),
                                   rod.interface->dt_limit, next->t_stop - t_next});
    if (pipelined_ && bound > 0.0) post_advance_ahead(bound, t_next, 0.0);
    fluid_step = fluid_.finish_advance();
    return rod;
  }
  const std::array<cosim::Connection*, 2> both{&fluid_.connection(), &structure_.connection()};
  cosim::await_replies(
      both, std::max(fluid_.options().advance_timeout, structure_.options().advance_timeout));
  cosim::Advanced rod = finish_structure_advance();
  fluid_step = fluid_.finish_advance();
  return rod;
}

double next_time(double t, double dt, double t_stop) {
  return (t_stop - (t + dt) <= 1e-12 * std::max(1.0, std::abs(t_stop))) ? t_stop : t + dt;
}

void CoupledRun::abandon() noexcept {
  fluid_.abandon_outstanding();
  structure_.abandon_outstanding();
  ahead_ = Ahead::none;
  ahead_advance_ = false;
}

void CoupledRun::settle() {
  if (ahead_ == Ahead::coupled) {
    throw std::logic_error(
        "CoupledRun: the next coupled step's requests were sent ahead; take that step before any "
        "other request (NextStepFollows said it would follow)");
  }
  if (ahead_ == Ahead::none) return;
  try {
    finish_interface();
    if (ahead_advance_ && !fluid_.finish_advance().skipped) {
      throw std::logic_error(
          "CoupledRun: the fluid took the held step sent ahead (its residual was not below the "
          "hold's tolerance); the run must take that step with held_step() before settle()");
    }
  } catch (...) {
    abandon();
    throw;
  }
  ahead_ = Ahead::none;
  ahead_advance_ = false;
}

bool CoupledRun::sent_ahead(Ahead phase, double t_stop, const char* caller) {
  if (ahead_ != Ahead::none && ahead_ != phase) settle();  // a held step's: taken; coupled: throws
  if (ahead_ != phase) return false;
  if (ahead_advance_ && t_stop != ahead_t_stop_) {
    throw std::logic_error(std::string(caller) + ": the step sent ahead was bounded by t_stop = " +
                           std::to_string(ahead_t_stop_) +
                           ", this call gives t_stop = " + std::to_string(t_stop));
  }
  return true;
}

StepRecord CoupledRun::step(double t_stop, const NextStepFollows& next_follows) {
  const bool posted = sent_ahead(Ahead::coupled, t_stop, "CoupledRun::step");
  const bool advance_posted = posted && ahead_advance_;
  const auto start = posted ? last_end_ : Clock::now();
  const auto f0 = fluid_.stats(), s0 = structure_.stats();
  StepRecord r;
  cosim::StepInfo fluid_step;
  cosim::Advanced rod;
  std::optional<cosim::Pressures> load;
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
    r.dt = std::min({r.dt_fluid, r.dt_b, r.dt_structure, t_stop - time_});
    r.limiter = r.dt == r.dt_fluid       ? Limiter::fluid_cfl
                : r.dt == r.dt_b         ? Limiter::boundary
                : r.dt == r.dt_structure ? Limiter::structure
                                         : Limiter::output;
    if (!(r.dt > 0.0) || !std::isfinite(r.dt)) {
      throw std::runtime_error("no usable time step at t = " + std::to_string(time_) +
                               ": dt = " + std::to_string(r.dt) + " (dt_CFL " +
                               std::to_string(r.dt_fluid) + ", dt_b " + std::to_string(r.dt_b) +
                               ", t_stop " + std::to_string(t_stop) + ")");
    }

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
  r.energies = rod.energies.value_or(cosim::Energies{});
  last_end_ = Clock::now();
  r.step_seconds = std::chrono::duration<double>(last_end_ - start).count();
  const double fluid_advance = fluid_.stats().last_service_seconds;
  const double rod_advance = structure_.stats().last_service_seconds;
  const double in_solvers =
      (fluid_.stats().service_seconds - f0.service_seconds - fluid_advance) +
      (structure_.stats().service_seconds - s0.service_seconds - rod_advance) +
      std::max(fluid_advance, rod_advance);
  r.messaging_seconds = std::max(0.0, r.step_seconds - in_solvers);
  return r;
}

void CoupledRun::checkpoint(const std::string& prefix) {
  settle();
  fluid_.checkpoint(prefix + ".fluid");
  structure_.checkpoint(prefix + ".structure");
}

void CoupledRun::restore(const std::string& prefix) {
  settle();
  dt_fluid_ = fluid_.restore(prefix + ".fluid").stable_dt;
  cosim::Advanced rod = structure_.restore(prefix + ".structure");
  interface_ = std::move(*rod.interface);
  time_ = rod.step.time;
  steps_ = rod.step.step;
}

StepRecord CoupledRun::held_step(double t_stop, double t_held,
                                 const NextStepFollows& next_follows) {
  const bool posted = sent_ahead(Ahead::held, t_stop, "CoupledRun::held_step");
  const bool advance_posted = posted && ahead_advance_;
  const auto start = posted ? last_end_ : Clock::now();
  const double service0 = fluid_.stats().service_seconds;
  StepRecord r;
  InterfaceGeometry held = interface_.geometry;
  std::fill(held.velocities.begin(), held.velocities.end(), 0.0);  // held: at rest
  cosim::StepInfo s;
  try {
    // One round trip: SET_INTERFACE with REQUEST_PRESSURE (the load the held rod carries, for the
    // history) and ADVANCE together (dt_CFL came with the last reply), and with them the next
    // held step's requests when one follows.
    if (!posted) post_interface(interface_, held);
    ahead_ = Ahead::none;
    ahead_advance_ = false;
    const bool ask = !(dt_fluid_ > 0.0);
    std::optional<cosim::Pressures> load;
    if (ask) {
      fluid_.post_stable_dt();
      load = finish_interface();
      dt_fluid_ = fluid_.finish_stable_dt();
    }
    r.dt_fluid = dt_fluid_;
    r.dt_b = r.dt_structure = cosim::kInfinity;
    r.dt = std::min(r.dt_fluid, t_stop - t_held);
    r.limiter = r.dt == r.dt_fluid ? Limiter::fluid_cfl : Limiter::output;
    if (!(r.dt > 0.0) || !std::isfinite(r.dt)) {
      throw std::runtime_error("no usable time step in the held phase: dt = " +
                               std::to_string(r.dt));
    }
    if (!advance_posted) fluid_.post_advance(r.dt, t_held, 0);
    const double t_next = t_held + r.dt;
    const std::optional<NextStep> next =
        next_follows ? next_follows(t_next) : std::optional<NextStep>{};
    if (next) {
      post_interface(interface_, held);
      ahead_ = Ahead::held;
      ahead_t_stop_ = next->t_stop;
      const double bound = next->t_stop - t_next;
      if (pipelined_ && bound > 0.0) post_advance_ahead(bound, t_next, next->hold_tolerance);
    }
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

}  // namespace thinfsi::coordinator
