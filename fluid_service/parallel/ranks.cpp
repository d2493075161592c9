#include "ranks.hpp"

#include "call_message.hpp"
#include "collectives.hpp"
#include "failure.hpp"
#include "mpi_team.hpp"

#include <chrono>
#include <cstdint>
#include <exception>
#include <string>
#include <thread>
#include <vector>

namespace thinfsi::fluid_parallel {
namespace coupling = thinfsi::coupling;
namespace {

enum Call : int {
  kStop,
  kInterface,
  kStableDt,
  kAdvance,
  kOutput,
  kCheckpoint,
  kRestore,
  kPressures,
  kSaveStep,
  kRepeatStep,
  kInterfacePressures
};

// A call and its arguments go out in one broadcast of CallMessage::kHeadBytes (and a second for
// arguments that do not fit), non-blocking on both sides (a non-blocking broadcast matches only
// another one).
void send_call(CallMessage& m, MPI_Comm comm) {
  MPI_Request request;
  MPI_Ibcast(m.head(), int(CallMessage::kHeadBytes), MPI_CHAR, 0, comm, &request);
  MPI_Wait(&request, MPI_STATUS_IGNORE);
  if (m.rest_size() > 0) MPI_Bcast(m.rest(), int(m.rest_size()), MPI_CHAR, 0, comm);
}

void send_call(Call call, MPI_Comm comm) {
  CallMessage m(call);
  send_call(m, comm);
}

// A follower waits for the next call without spinning a core: rank 0 may wait on the
// coordinator for a long time.
CallMessage next_call(MPI_Comm comm) {
  CallMessage m;
  int done = 0;
  MPI_Request request;
  MPI_Ibcast(m.head(), int(CallMessage::kHeadBytes), MPI_CHAR, 0, comm, &request);
  for (int spins = 0;; ++spins) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    if (spins > 1000) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  if (m.rest_size() > 0) MPI_Bcast(m.rest(), int(m.rest_size()), MPI_CHAR, 0, comm);
  return m;
}

void put(CallMessage& m, const coupling::PressureQuery& q) {
  m.put(q.points), m.put(q.normals), m.put(q.offsets), m.put(std::int64_t(q.rod));
}

coupling::PressureQuery get_query(CallMessage& m) {
  coupling::PressureQuery q;
  q.points = m.get_doubles(), q.normals = m.get_doubles(), q.offsets = m.get_doubles();
  q.rod = int(m.get_int64());
  return q;
}

void put(CallMessage& m, const coupling::InterfaceGeometry& g) {
  m.put(g.points), m.put(g.velocities), m.put(g.thickness), m.put(std::int64_t(g.rod));
}

coupling::InterfaceGeometry get_geometry(CallMessage& m) {
  coupling::InterfaceGeometry g;
  g.points = m.get_doubles(), g.velocities = m.get_doubles(), g.thickness = m.get_double();
  g.rod = int(m.get_int64());  // which rod (a new one takes the next number on every rank)
  return g;
}

// After a call every rank runs `agree`: the first rank that failed sends its error to every
// rank. On rank 0 it returns normally when no rank failed, rethrows its own error when rank 0
// failed first (as on one process), and throws the other rank's error otherwise.
void agree(std::exception_ptr error, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  Failure mine;
  if (error) mine = failure_of(error);
  const int key =
      int(min_over_ranks(comm, double(failure_key(error ? &mine : nullptr, rank, size)), 15));
  if (key == kNoFailureAt * size) return;
  const int first = failure_rank(key, size);
  if (first == 0) {
    if (rank == 0) std::rethrow_exception(error);
    return;
  }
  std::string bytes = rank == first ? packed(mine) : std::string();
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, first, comm);
  bytes.resize(std::size_t(n));
  MPI_Bcast(bytes.data(), int(n), MPI_CHAR, first, comm);
  if (rank == 0) report(unpacked(bytes), first, size, error);
}

// Runs `f` on this rank and agrees on the outcome with the others.
template <class F>
void on_every_rank(MPI_Comm comm, F&& f) {
  std::exception_ptr error;
  try {
    f();
  } catch (...) {
    error = std::current_exception();
  }
  agree(error, comm);
}

}  // namespace

LeaderFluid::LeaderFluid(thinfsi::fluid_service::CoupledFluid& local, MPI_Comm comm)
    : local_(local), comm_(comm) {}

LeaderFluid::~LeaderFluid() {
  send_call(kStop, comm_);
}

// Every call but the last: the undo of a refused step goes first, on every rank.
void LeaderFluid::send(CallMessage& m) {
  if (undo_first_) m.set_undo_first();
  send_call(m, comm_);
  if (undo_first_) local_.undo_step(), undo_first_ = false;
}

coupling::SolverInfo LeaderFluid::info() const {
  return local_.info();
}

// Every rank samples the points its block holds; rank 0 puts them in point order.
coupling::Pressures LeaderFluid::pressures(const coupling::PressureQuery& query) {
  CallMessage m(kPressures);
  put(m, query);
  send(m);
  coupling::Pressures p;
  on_every_rank(comm_, [&] { p = local_.pressures(query); });
  return p;
}

// One call of the ranks for both halves (CoupledFluid::set_interface_and_pressures), with no
// agreement after it: its gather brings any rank's error to rank 0, and so does advance's.
coupling::Pressures LeaderFluid::set_interface_and_pressures(
    const coupling::InterfaceGeometry& geometry, const coupling::PressureQuery& query) {
  CallMessage m(kInterfacePressures);
  put(m, geometry), put(m, query);
  send(m);
  return local_.set_interface_and_pressures(geometry, query);  // (its gather brings any error)
}

void LeaderFluid::set_interface(const coupling::InterfaceGeometry& geometry) {
  CallMessage m(kInterface);
  put(m, geometry);
  send(m);
  on_every_rank(comm_, [&] { local_.set_interface(geometry); });
}

double LeaderFluid::stable_dt() {
  CallMessage m(kStableDt);
  send(m);
  double dt = 0;
  on_every_rank(comm_, [&] { dt = local_.stable_dt(); });
  return dt;
}

coupling::StepInfo LeaderFluid::advance(double dt) {
  CallMessage m(kAdvance);
  m.put(dt);
  send(m);
  try {
    return local_.advance(dt);  // (its row sums' gather brings any rank's error)
  } catch (...) {  // refused: the blocks whose own step was fine undo it with the next call
    undo_first_ = true;
    throw;
  }
}

void LeaderFluid::output(const coupling::Output& request) {
  CallMessage m(kOutput);
  m.put(request.path), m.put(request.time), m.put(request.step);
  send(m);
  on_every_rank(comm_, [&] { local_.output(request); });
}

void LeaderFluid::checkpoint(const std::string& path) {
  CallMessage m(kCheckpoint);
  m.put(path);
  send(m);
  on_every_rank(comm_, [&] { local_.checkpoint(path); });
}

coupling::StepInfo LeaderFluid::restore(const std::string& path) {
  CallMessage m(kRestore);
  m.put(path);
  send(m);
  coupling::StepInfo info;
  on_every_rank(comm_, [&] { info = local_.restore(path); });
  return info;
}

void LeaderFluid::save_step() {
  CallMessage m(kSaveStep);
  send(m);
  on_every_rank(comm_, [&] { local_.save_step(); });
}

coupling::StepInfo LeaderFluid::repeat_step() {
  CallMessage m(kRepeatStep);
  send(m);
  coupling::StepInfo info;
  on_every_rank(comm_, [&] { info = local_.repeat_step(); });
  return info;
}

void follow(thinfsi::fluid_service::CoupledFluid& local, MPI_Comm comm) {
  for (;;) {
    CallMessage m = next_call(comm);
    if (m.undo_first()) local.undo_step();  // (as rank 0 does after sending, LeaderFluid::send)
    // (the arguments are read outside the call: a message the ranks disagree on is a bug, not
    // the call's error to report)
    switch (Call(m.call())) {
      case kStop:
        return;
      case kInterface: {
        const coupling::InterfaceGeometry g = get_geometry(m);
        on_every_rank(comm, [&] { local.set_interface(g); });
        break;
      }
      case kInterfacePressures: {  // (as advance: a follower's error goes to rank 0 in the gather)
        const coupling::InterfaceGeometry g = get_geometry(m);
        const coupling::PressureQuery q = get_query(m);
        local.set_interface_and_pressures(g, q);
        break;
      }
      case kPressures: {
        const coupling::PressureQuery q = get_query(m);
        on_every_rank(comm, [&] { local.pressures(q); });
        break;
      }
      case kStableDt:
        on_every_rank(comm, [&] { local.stable_dt(); });
        break;
      case kAdvance: {
        const double dt = m.get_double();
        local.advance(dt);
        break;
      }
      case kOutput: {
        coupling::Output r;
        r.path = m.get_string(), r.time = m.get_double(), r.step = m.get_int64();
        on_every_rank(comm, [&] { local.output(r); });
        break;
      }
      case kCheckpoint: {
        const std::string p = m.get_string();
        on_every_rank(comm, [&] { local.checkpoint(p); });
        break;
      }
      case kRestore: {
        const std::string p = m.get_string();
        on_every_rank(comm, [&] { local.restore(p); });
        break;
      }
      case kSaveStep:
        on_every_rank(comm, [&] { local.save_step(); });
        break;
      case kRepeatStep:
        on_every_rank(comm, [&] { local.repeat_step(); });
        break;
    }
  }
}

}  // namespace thinfsi::fluid_parallel
