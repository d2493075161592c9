#include "ranks.hpp"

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
  kRepeatStep
};

// Non-blocking on both sides (a non-blocking broadcast matches only another one).
void send_call(Call call, MPI_Comm comm) {
  int c = call;
  MPI_Request request;
  MPI_Ibcast(&c, 1, MPI_INT, 0, comm, &request);
  MPI_Wait(&request, MPI_STATUS_IGNORE);
}

// A follower waits for the next call without spinning a core: rank 0 may wait on the
// coordinator for a long time.
Call next_call(MPI_Comm comm) {
  int c = kStop, done = 0;
  MPI_Request request;
  MPI_Ibcast(&c, 1, MPI_INT, 0, comm, &request);
  for (int spins = 0;; ++spins) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return Call(c);
    if (spins > 1000) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

void bcast(std::vector<double>& v, MPI_Comm comm) {
  std::uint64_t n = v.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm);
  v.resize(std::size_t(n));
  MPI_Bcast(v.data(), int(n), MPI_DOUBLE, 0, comm);
}

void bcast(std::string& s, MPI_Comm comm) {
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm);
  s.resize(std::size_t(n));
  MPI_Bcast(s.data(), int(n), MPI_CHAR, 0, comm);
}

void bcast_query(coupling::PressureQuery& q, MPI_Comm comm) {
  bcast(q.points, comm), bcast(q.normals, comm), bcast(q.offsets, comm);
  std::int64_t rod = q.rod;
  MPI_Bcast(&rod, 1, MPI_INT64_T, 0, comm);
  q.rod = int(rod);
}

void bcast(double& x, MPI_Comm comm) {
  MPI_Bcast(&x, 1, MPI_DOUBLE, 0, comm);
}
void bcast(std::int64_t& x, MPI_Comm comm) {
  MPI_Bcast(&x, 1, MPI_INT64_T, 0, comm);
}

// After a call every rank runs `agree`: the first rank that failed sends its error to every
// rank. On rank 0 it returns normally when no rank failed, rethrows its own error when rank 0
// failed first (as on one process), and throws the other rank's error otherwise.
void agree(std::exception_ptr error, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // A rank whose rows were fine while another's were not says so; the other one says why.
  bool secondary = false;
  if (error) try {
      std::rethrow_exception(error);
    } catch (const thinfsi::fluid::NonPhysicalElsewhere&) {
      secondary = true;
    } catch (...) {
    }
  int mine = error ? (secondary ? size + rank : rank) : 2 * size, first = 2 * size;
  MPI_Request request;
  MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm, &request);
  wait_all(1, &request);
  if (first == 2 * size) return;
  if (first >= size) first -= size;
  if (first == 0) {
    if (rank == 0) std::rethrow_exception(error);
    return;
  }
  int code = int(coupling::ErrorCode::model_failure);
  std::string message;
  if (rank == first) try {
      std::rethrow_exception(error);
    } catch (const coupling::CouplingError& e) {
      code = int(e.code()), message = e.info().message;
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "an unknown exception";
    }
  MPI_Bcast(&code, 1, MPI_INT, first, comm);
  std::uint64_t n = message.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, first, comm);
  message.resize(std::size_t(n));
  MPI_Bcast(message.data(), int(n), MPI_CHAR, first, comm);
  if (rank == 0)
    throw coupling::ModelError(
        coupling::ErrorCode(code),
        "fluid rank " + std::to_string(first) + " of " + std::to_string(size) + ": " + message);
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

coupling::SolverInfo LeaderFluid::info() const {
  return local_.info();
}

// Every rank samples the points its block holds; rank 0 puts them in point order.
coupling::Pressures LeaderFluid::pressures(const coupling::PressureQuery& query) {
  send_call(kPressures, comm_);
  coupling::PressureQuery q = query;
  bcast_query(q, comm_);
  coupling::Pressures p;
  on_every_rank(comm_, [&] { p = local_.pressures(q); });
  return p;
}

void LeaderFluid::set_interface(const coupling::InterfaceGeometry& geometry) {
  send_call(kInterface, comm_);
  coupling::InterfaceGeometry g = geometry;
  bcast(g.points, comm_), bcast(g.velocities, comm_), bcast(g.thickness, comm_);
  std::int64_t rod = g.rod;  // which rod (a new one takes the next number on every rank)
  bcast(rod, comm_);
  on_every_rank(comm_, [&] { local_.set_interface(g); });
}

double LeaderFluid::stable_dt() {
  send_call(kStableDt, comm_);
  double dt = 0;
  on_every_rank(comm_, [&] { dt = local_.stable_dt(); });
  return dt;
}

coupling::StepInfo LeaderFluid::advance(double dt) {
  send_call(kAdvance, comm_);
  bcast(dt, comm_);
  coupling::StepInfo info;
  on_every_rank(comm_, [&] { info = local_.advance(dt); });
  return info;
}

void LeaderFluid::output(const coupling::Output& request) {
  send_call(kOutput, comm_);
  coupling::Output r = request;
  bcast(r.path, comm_), bcast(r.time, comm_), bcast(r.step, comm_);
  on_every_rank(comm_, [&] { local_.output(r); });
}

void LeaderFluid::checkpoint(const std::string& path) {
  send_call(kCheckpoint, comm_);
  std::string p = path;
  bcast(p, comm_);
  on_every_rank(comm_, [&] { local_.checkpoint(p); });
}

coupling::StepInfo LeaderFluid::restore(const std::string& path) {
  send_call(kRestore, comm_);
  std::string p = path;
  bcast(p, comm_);
  coupling::StepInfo info;
  on_every_rank(comm_, [&] { info = local_.restore(p); });
  return info;
}

void LeaderFluid::save_step() {
  send_call(kSaveStep, comm_);
  on_every_rank(comm_, [&] { local_.save_step(); });
}

coupling::StepInfo LeaderFluid::repeat_step() {
  send_call(kRepeatStep, comm_);
  coupling::StepInfo info;
  on_every_rank(comm_, [&] { info = local_.repeat_step(); });
  return info;
}

void follow(thinfsi::fluid_service::CoupledFluid& local, MPI_Comm comm) {
  for (;;) {
    const Call call = next_call(comm);
    switch (call) {
      case kStop:
        return;
      case kInterface: {
        coupling::InterfaceGeometry g;
        bcast(g.points, comm), bcast(g.velocities, comm), bcast(g.thickness, comm);
        std::int64_t rod = 0;
        bcast(rod, comm);
        g.rod = int(rod);
        on_every_rank(comm, [&] { local.set_interface(g); });
        break;
      }
      case kPressures: {
        coupling::PressureQuery q;
        bcast_query(q, comm);
        on_every_rank(comm, [&] { local.pressures(q); });
        break;
      }
      case kStableDt:
        on_every_rank(comm, [&] { local.stable_dt(); });
        break;
      case kAdvance: {
        double dt = 0;
        bcast(dt, comm);
        on_every_rank(comm, [&] { local.advance(dt); });
        break;
      }
      case kOutput: {
        coupling::Output r;
        bcast(r.path, comm), bcast(r.time, comm), bcast(r.step, comm);
        on_every_rank(comm, [&] { local.output(r); });
        break;
      }
      case kCheckpoint: {
        std::string p;
        bcast(p, comm);
        on_every_rank(comm, [&] { local.checkpoint(p); });
        break;
      }
      case kRestore: {
        std::string p;
        bcast(p, comm);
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
