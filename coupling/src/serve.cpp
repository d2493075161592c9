// The service side of the protocol: one state machine per role, and the serving loop.
//
// Session states (docs/protocol.md, "State machines"):
//   fluid:     AWAIT_HELLO -> READY --SET_INTERFACE--> INTERFACE_SET --ADVANCE--> READY
//   structure: AWAIT_HELLO -> READY --SET_PRESSURES--> LOADED --ADVANCE--> READY
// Output, checkpoint, restore and queries are accepted in READY and in the middle state.
// Every request after HELLO must carry the session token of the first HELLO (SessionGuard).
#include "coupling/serve.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "coupling/codec.hpp"
#include "coupling/limits.hpp"

namespace thinfsi::coupling {
namespace {

using Clock = std::chrono::steady_clock;

// How long a service's exit may wait for its SHUTDOWN reply to go out (normally microseconds).
constexpr Duration kShutdownLinger{1000};

std::string origin_of(const SolverInfo& info) {
  return std::string(role_name(info.role)) + " '" + info.name + "'";
}

Message error_reply(const Message* request, const SolverInfo& info, ErrorInfo e) {
  e.origin = origin_of(info);
  Message reply{.body = Error{std::move(e)}};
  if (request) reply.sequence = request->sequence;
  return reply;
}

Message violation(const Message& request, const SolverInfo& info, Kind expected,
                  const std::string& accepted) {
  return error_reply(
      &request, info,
      ErrorInfo{.code = ErrorCode::protocol_violation,
                .message = origin_of(info) + " cannot take " +
                           std::string(kind_name(request.kind())) + " now; it accepts " + accepted,
                .expected = expected,
                .received = request.kind()});
}

// The checks every session makes before its role's dispatch: one frame, a valid envelope, the
// same protocol version, HELLO first, a matching role and the owner's session. Then times the
// dispatch and turns model exceptions into Error replies.
template <class Dispatch>
Message handle_common(const Incoming& in, const SolverInfo& info, bool& greeted,
                      SessionGuard& guard, Dispatch&& dispatch) {
  if (in.frames != 1) {
    return error_reply(
        nullptr, info,
        {.code = ErrorCode::malformed,
         .message = "a request must be one frame; this one had " + std::to_string(in.frames)});
  }
  Message request;
  try {
    request = decode(in.bytes);
  } catch (const CouplingError& e) {
    return error_reply(nullptr, info, e.info());
  }
  if (request.version != kProtocolVersion) {
    std::string client = "the coordinator";
    if (const auto* h = std::get_if<Hello>(&request.body)) client = "'" + h->client_name + "'";
    return error_reply(
        &request, info,
        {.code = ErrorCode::version_mismatch,
         .message = client + " speaks protocol version " + std::to_string(request.version) +
                    " but " + origin_of(info) + " speaks version " +
                    std::to_string(kProtocolVersion) + "; use matching builds",
         .expected_version = kProtocolVersion,
         .received_version = request.version});
  }
  if (const auto* h = std::get_if<Hello>(&request.body)) {
    if (h->expected_role != info.role && h->expected_role != Role::unspecified) {
      return error_reply(
          &request, info,
          {.code = ErrorCode::role_mismatch,
           .message = "'" + h->client_name + "' expects a " +
                      std::string(role_name(h->expected_role)) + " service but " + origin_of(info) +
                      " is a " + std::string(role_name(info.role)) + "; check the endpoints"});
    }
    if (!h->case_digest.empty() && !info.case_digest.empty() &&
        h->case_digest != info.case_digest) {
      return error_reply(
          &request, info,
          {.code = ErrorCode::case_mismatch,
           .message = case_mismatch_message(h->case_digest, origin_of(info), info.case_digest)});
    }
    std::string token;
    try {
      token = guard.greet(request, origin_of(info));
    } catch (const CouplingError& e) {
      return error_reply(&request, info, e.info());
    }
    greeted = true;
    return Message{.sequence = request.sequence, .body = HelloReply{info, std::move(token)}};
  }
  if (!greeted) return violation(request, info, Kind::hello, "HELLO first");
  try {
    guard.check_owner(request, origin_of(info));
  } catch (const CouplingError& e) {
    return error_reply(&request, info, e.info());
  }
  const auto start = Clock::now();
  Message reply;
  try {
    reply = dispatch(request);
  } catch (const CouplingError& e) {
    return error_reply(&request, info, e.info());
  } catch (const std::exception& e) {
    return error_reply(&request, info, {.code = ErrorCode::model_failure, .message = e.what()});
  }
  reply.sequence = request.sequence;
  reply.service_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return reply;
}

// Runs `use` on the confined path; a failure's message names the path as the peer sent it.
template <class Use>
auto with_path(const ConfinedPath& p, Use&& use) {
  try {
    return use(p.path());
  } catch (const CouplingError& e) {
    ErrorInfo info = e.info();
    info.message = p.readable(info.message);
    throw CouplingError(info);
  } catch (const std::exception& e) {
    throw std::runtime_error(p.readable(e.what()));
  }
}

// OUTPUT and CHECKPOINT are answered alike by either kind of model.
template <class Model>
std::optional<Message> files_request(Model& model, const Message& m, SessionGuard& guard,
                                     const std::string& origin) {
  if (const auto* r = std::get_if<Output>(&m.body)) {
    const ConfinedPath path = guard.confine(r->path, Kind::output, origin);
    with_path(path, [&](const std::string& p) {
      Output o = *r;
      o.path = p;
      model.output(o);
    });
    return Message{.body = Ack{}};
  }
  if (const auto* r = std::get_if<Checkpoint>(&m.body)) {
    const ConfinedPath path = guard.confine(r->path, Kind::checkpoint, origin);
    with_path(path, [&](const std::string& p) { model.checkpoint(p); });
    return Message{.body = Ack{}};
  }
  return std::nullopt;
}

// ADVANCE save_state from a coordinator that did not check the capability.
void check_can_save(const Advance& a, const SolverInfo& info, bool repeats) {
  if (a.save_state && !repeats)
    throw ModelError(ErrorCode::not_supported,
                     origin_of(info) + " cannot keep its state for a repeated step (ADVANCE " +
                         "save_state): it does not offer \"" + kRepeatStep +
                         "\"; use the explicit coupling scheme with it");
}

// REPEAT_STEP with nothing kept to go back to.
void check_saved(bool saved, const SolverInfo& info) {
  if (!saved)
    throw ModelError(ErrorCode::protocol_violation,
                     origin_of(info) + " has no state to repeat a step from: send ADVANCE with " +
                         "save_state first (a RESTORE forgets the kept state)");
}

void check_dt(const Advance& a) {
  if (!(a.dt > 0.0) || (!std::isfinite(a.dt) && !a.cfl_bounded)) {
    throw ModelError(ErrorCode::invalid_argument, std::string("ADVANCE needs a ") +
                                                      (a.cfl_bounded ? "" : "finite ") +
                                                      "dt > 0; got " + std::to_string(a.dt));
  }
}

template <class Session>
ServeResult serve_loop(Session& session, ServerSocket& socket, const ServeOptions& options) {
  auto last = Clock::now();
  bool parent_gone = false;
  // Until the first request the service waits at least first_request_grace (serve.hpp).
  Duration idle = std::max(options.idle_timeout, options.first_request_grace);
  for (;;) {
    if (options.stop && options.stop->load()) return ServeResult::stopped;
    auto in = socket.receive(options.poll_interval);
    if (!in) {
      if (options.idle_timeout.count() > 0 && Clock::now() - last > idle) return ServeResult::idle;
      if (options.parent_pid > 0 && !parent_gone && getppid() != pid_t(options.parent_pid)) {
        parent_gone = true;
      }
      if (parent_gone && Clock::now() - last > options.parent_gone_grace)
        return ServeResult::parent_gone;
      continue;
    }
    socket.send(encode(session.handle(*in)));
    // Give ZeroMQ's I/O thread the core now to put the reply on the wire: the next request may
    // be a pipelined ADVANCE that keeps every core busy for milliseconds.
    std::this_thread::yield();
    last = Clock::now();
    idle = options.idle_timeout;
    if (session.finished()) {
      // The socket drops unsent replies when it closes; the SHUTDOWN reply must go out, or the
      // coordinator sees this service gone instead of its ack.
      socket.linger_on_close(kShutdownLinger);
      return ServeResult::shutdown;
    }
  }
}

// Larger than any velocity [m/s] or pressure [Pa] of a run, and than any length [m] when the
// fluid's grid is not known: a value beyond it is refused.
constexpr double kAbsurdValue = 1e12;

// The largest coordinate [m] a fluid takes: a thousand domain sizes from the origin.
double coordinate_bound(const SolverInfo& info) {
  if (!info.fluid) return kAbsurdValue;
  const FluidGridInfo& g = *info.fluid;
  const double size = std::max(std::fabs(g.nx * g.dx), std::fabs(g.ny * g.dy));
  const double origin = std::max(std::fabs(g.x0), std::fabs(g.y0));
  const double bound = 1e3 * (size + origin);
  return bound > 0.0 && std::isfinite(bound) ? bound : kAbsurdValue;
}

constexpr const char* kFluidAccepts =
    "SET_INTERFACE, REQUEST_PRESSURE, QUERY_STABLE_DT, ADVANCE (after SET_INTERFACE), OUTPUT, "
    "CHECKPOINT, RESTORE, REPEAT_STEP, SHUTDOWN";
constexpr const char* kStructureAccepts =
    "GET_INTERFACE, SET_PRESSURES, ADVANCE (after SET_PRESSURES), OUTPUT, CHECKPOINT, RESTORE, "
    "REPEAT_STEP, SHUTDOWN";

}  // namespace

// ---- fluid ----

FluidSession::FluidSession(FluidModel& model, std::string case_digest, std::string run_folder,
                           std::ostream* log)
    : model_(model), info_(model.info()), guard_(std::move(run_folder), log) {
  info_.role = Role::fluid;
  info_.case_digest = std::move(case_digest);
  info_.capabilities.push_back(kPipelinedStep);  // the session implements it for any model
  if (model.repeats_steps()) info_.capabilities.push_back(kRepeatStep);
}

Message FluidSession::handle(const Incoming& request) {
  return handle_common(request, info_, greeted_, guard_,
                       [this](const Message& m) { return dispatch(m); });
}

Message FluidSession::dispatch(const Message& m) {
  if (const auto* r = std::get_if<SetInterface>(&m.body)) {
    check_interface(r->geometry);
    if (r->pressures) check_query(*r->pressures);
    if (!r->pressures) {
      model_.set_interface(r->geometry);
      interface_set_ = true;
      return {.body = Ack{}};
    }
    try {
      Message reply{
          .body = PressureReply{model_.set_interface_and_pressures(r->geometry, *r->pressures)}};
      interface_set_ = true;
      return reply;
    } catch (const PressureRequestError&) {  // (a model on several processes may not say)
      interface_set_ = true;
      throw;
    }
  }
  if (const auto* r = std::get_if<RequestPressure>(&m.body)) {
    if (!interface_set_) return violation(m, info_, Kind::set_interface, "SET_INTERFACE first");
    check_query(r->query);
    return {.body = PressureReply{model_.pressures(r->query)}};
  }
  if (std::holds_alternative<QueryStableDt>(m.body)) {
    return {.body = StableDtReply{model_.stable_dt()}};
  }
  if (const auto* r = std::get_if<Advance>(&m.body)) {
    if (!interface_set_) return violation(m, info_, Kind::set_interface, "SET_INTERFACE first");
    if (r->load) {
      throw ModelError(ErrorCode::invalid_argument,
                       "ADVANCE with a load is for structures; a fluid takes no load");
    }
    return advance(*r);
  }
  if (auto reply = files_request(model_, m, guard_, origin_of(info_))) return std::move(*reply);
  if (const auto* r = std::get_if<Restore>(&m.body)) {
    const ConfinedPath path = guard_.confine(r->path, Kind::restore, origin_of(info_));
    Advanced a{with_path(path, [&](const std::string& p) { return model_.restore(p); }),
               std::nullopt, std::nullopt};
    interface_set_ = false;
    last_stable_dt_ = a.step.stable_dt;
    last_residual_ = kInfinity;
    saved_ = false;
    return {.body = std::move(a)};
  }
  if (std::holds_alternative<RepeatStep>(m.body)) {
    check_saved(saved_, info_);
    Advanced a{model_.repeat_step(), std::nullopt, std::nullopt};
    interface_set_ = false;
    last_stable_dt_ = saved_stable_dt_;
    last_residual_ = saved_residual_;
    if (!(a.step.stable_dt > 0.0)) a.step.stable_dt = last_stable_dt_;
    return {.body = std::move(a)};
  }
  if (std::holds_alternative<Shutdown>(m.body)) {
    finished_ = true;
    return {.body = Ack{}};
  }
  return violation(m, info_, interface_set_ ? Kind::advance : Kind::set_interface, kFluidAccepts);
}

// The interface of SET_INTERFACE: at least two nodes, as many as the first one had (a run's
// interface keeps its nodes), finite coordinates within the bound, a thickness in [0, bound].
void FluidSession::check_interface(const InterfaceGeometry& g) {
  if (g.points.size() < 4) {
    throw ModelError(ErrorCode::invalid_argument, "the interface needs at least two points");
  }
  const auto first = interface_values_.find(g.rod);
  if (first != interface_values_.end() && g.points.size() != first->second) {
    throw ModelError(ErrorCode::invalid_argument,
                     "SET_INTERFACE carries " + std::to_string(g.points.size() / 2) +
                         " nodes but this run's interface " + std::to_string(g.rod) + " has " +
                         std::to_string(first->second / 2) +
                         " (its first SET_INTERFACE's); an interface keeps its nodes");
  }
  const double bound = coordinate_bound(info_);
  check_values(g.points, bound, "SET_INTERFACE points", "m");
  check_values(g.velocities, kAbsurdValue, "SET_INTERFACE velocities", "m/s");
  check_values(std::span<const double>(&g.thickness, 1), bound, "SET_INTERFACE thickness", "m");
  if (g.thickness < 0.0) {
    throw ModelError(ErrorCode::invalid_argument,
                     "SET_INTERFACE thickness " + std::to_string(g.thickness) + " m is negative");
  }
  interface_values_[g.rod] = g.points.size();
}

// A pressure query: finite points, normals and offsets within the bounds.
void FluidSession::check_query(const PressureQuery& q) const {
  const double bound = coordinate_bound(info_);
  check_values(q.points, bound, "pressure query points", "m");
  check_values(q.normals, kAbsurdValue, "pressure query normals", "");
  check_values(q.offsets, bound, "pressure query offsets", "m");
}

// ADVANCE, with the "pipelined_step" options: the coordinator may send it before it knows the
// dt_CFL of the state the step starts from, so the fluid applies the bound itself.
Message FluidSession::advance(const Advance& r) {
  check_dt(r);
  check_can_save(r, info_, model_.repeats_steps());
  if (r.save_state) {
    model_.save_step();
    saved_ = true;
    saved_stable_dt_ = last_stable_dt_, saved_residual_ = last_residual_;
  }
  if (r.skip_below_residual > 0.0 && last_residual_ < r.skip_below_residual) {
    StepInfo held_back{.skipped = true};
    held_back.residual = last_residual_;
    held_back.stable_dt = last_stable_dt_;
    interface_set_ = false;
    return {.body = Advanced{held_back, std::nullopt, std::nullopt}};
  }
  double dt = r.dt;
  if (r.cfl_bounded)
    dt = std::min(dt, last_stable_dt_ > 0.0 ? last_stable_dt_ : model_.stable_dt());
  Advanced a{model_.advance(dt), std::nullopt, std::nullopt};  // a refusal throws: no change
  interface_set_ = false;
  a.step.dt = dt;
  // The coordinator bounds the next step with this dt_CFL (a pipelined step needs it).
  if (!(a.step.stable_dt > 0.0)) a.step.stable_dt = model_.stable_dt();
  last_stable_dt_ = a.step.stable_dt;
  last_residual_ = a.step.residual;
  return {.body = std::move(a)};
}

// ---- structure ----

StructureSession::StructureSession(StructureModel& model, std::string case_digest,
                                   std::string run_folder, std::ostream* log)
    : model_(model), info_(model.info()), guard_(std::move(run_folder), log) {
  info_.role = Role::structure;
  info_.case_digest = std::move(case_digest);
  info_.capabilities.push_back(kAdvanceWithPressures);
  if (model.repeats_steps()) info_.capabilities.push_back(kRepeatStep);
}

Message StructureSession::handle(const Incoming& request) {
  return handle_common(request, info_, greeted_, guard_,
                       [this](const Message& m) { return dispatch(m); });
}

InterfaceState StructureSession::state() const {
  return InterfaceState{model_.interface(), model_.quadrature(), model_.dt_limit()};
}

Message StructureSession::dispatch(const Message& m) {
  if (std::holds_alternative<GetInterface>(m.body)) {
    InterfaceState s = state();
    quadrature_points_ = s.quadrature.points.size() / 2;
    return {.body = InterfaceReply{std::move(s)}};
  }
  if (const auto* r = std::get_if<SetPressures>(&m.body)) {
    set_pressures(r->pressures, "SET_PRESSURES");
    return {.body = Ack{}};
  }
  if (const auto* r = std::get_if<Advance>(&m.body)) {
    if (r->cfl_bounded || r->skip_below_residual > 0.0) {
      throw ModelError(ErrorCode::invalid_argument,
                       "ADVANCE: cfl_bounded and skip_below_residual are for fluids; a structure "
                       "takes the dt it is given");
    }
    check_dt(*r);  // before the load is taken: a refused ADVANCE leaves the structure as it was
    check_can_save(*r, info_, model_.repeats_steps());
    if (r->save_state && (r->load || pressures_set_)) {
      model_.save_step();  // before this step's load
      saved_ = true;
    }
    if (r->load) set_pressures(*r->load, "ADVANCE's load");
    if (!pressures_set_) return violation(m, info_, Kind::set_pressures, "SET_PRESSURES first");
    Advanced a{model_.advance(r->dt), state(), model_.energies()};
    a.step.dt = r->dt;
    quadrature_points_ = a.interface->quadrature.points.size() / 2;
    pressures_set_ = false;
    return {.body = std::move(a)};
  }
  if (auto reply = files_request(model_, m, guard_, origin_of(info_))) return std::move(*reply);
  if (const auto* r = std::get_if<Restore>(&m.body)) {
    const ConfinedPath path = guard_.confine(r->path, Kind::restore, origin_of(info_));
    Advanced a{with_path(path, [&](const std::string& p) { return model_.restore(p); }), state(),
               model_.energies()};
    quadrature_points_ = a.interface->quadrature.points.size() / 2;
    pressures_set_ = false;
    saved_ = false;
    return {.body = std::move(a)};
  }
  if (std::holds_alternative<RepeatStep>(m.body)) {
    check_saved(saved_, info_);
    Advanced a{model_.repeat_step(), state(), model_.energies()};
    quadrature_points_ = a.interface->quadrature.points.size() / 2;
    pressures_set_ = false;
    return {.body = std::move(a)};
  }
  if (std::holds_alternative<Shutdown>(m.body)) {
    finished_ = true;
    return {.body = Ack{}};
  }
  return violation(m, info_, pressures_set_ ? Kind::advance : Kind::set_pressures,
                   kStructureAccepts);
}

void StructureSession::set_pressures(const Pressures& p, const char* what) {
  if (p.p_plus.size() != quadrature_points_) {
    throw ModelError(ErrorCode::invalid_argument,
                     std::string(what) + " carries " + std::to_string(p.p_plus.size()) +
                         " values per face; the structure has " +
                         std::to_string(quadrature_points_) +
                         " quadrature points (send GET_INTERFACE first)");
  }
  check_values(p.p_plus, kAbsurdValue, std::string(what) + " p_plus", "Pa");
  check_values(p.p_minus, kAbsurdValue, std::string(what) + " p_minus", "Pa");
  model_.set_pressures(p);
  pressures_set_ = true;
}

ServeResult serve(FluidModel& model, ServerSocket& socket, const ServeOptions& options) {
  FluidSession session(model, options.case_digest, options.run_folder, options.log);
  return serve_loop(session, socket, options);
}

ServeResult serve(StructureModel& model, ServerSocket& socket, const ServeOptions& options) {
  StructureSession session(model, options.case_digest, options.run_folder, options.log);
  return serve_loop(session, socket, options);
}

}  // namespace thinfsi::coupling
