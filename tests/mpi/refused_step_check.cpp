// A refused ADVANCE on several ranks (tests/mpi/CMakeLists.txt runs it on 3 and 4). The blocks
// do not vote after each RK stage: where a step fails on some blocks only, the others finish it,
// rank 0 learns of the failure with the row sums, and every rank undoes the step with the next
// call (fluid_service/parallel/ranks.cpp, LeaderFluid::send). cases/flexible_short.textproto on
// 40 x 60 cells (blocks of rows); one run makes a step of 200 times dt_CFL, which fails near the
// rod at the first stage while the blocks of uniform flow finish it, then a step of dt_CFL and
// SET_INTERFACE with its pressures; the other run makes the last two alone. The two must give the
// same bits (the step's totals, residual, dt_CFL and outflow, and the pressures), the refusal
// must name the earliest stage ("RK stage 1") and say the flow is unchanged, and the deferred
// path must have been taken: rank 0's own block finished the refused step before the undo.
// Prints what is wrong and exits 1, else exits 0.
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "case_setup.hpp"
#include "common/case_file.hpp"
#include "coupled_case.pb.h"
#include "fluid_model.hpp"
#include "mpi_team.hpp"
#include "ranks.hpp"
#include "rod_model.hpp"

namespace {

namespace coupling = thinfsi::coupling;

struct Outcome {
  coupling::StepInfo step;
  coupling::Pressures pressures;
  std::string refusal;    // the refused step's error ("" in the run without one)
  bool deferred = false;  // rank 0's block had finished the refused step before the undo
};

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

Outcome run(bool refuse, int ranks) {
  thinfsi::CoupledCase c;
  thinfsi::common::load_text_proto(std::string(THINFSI_ROOT) + "/cases/flexible_short.textproto",
                                   c);
  for (const char* o : {"grid.nx=40", "grid.ny=60"})
    thinfsi::common::apply_override(c, o);
  thinfsi::fluid_app::FluidSetup setup =
      thinfsi::fluid_app::fluid_setup_from(c, "flexible_short", false);
  setup.options.threads = 1;
  thinfsi::fluid_parallel::MpiTeam team(MPI_COMM_WORLD, setup.grid.nx, setup.grid.ny, {1, ranks},
                                        {});
  thinfsi::fluid_service::CoupledFluid local(setup, &team);
  Outcome out;
  if (team.rank() != 0) {
    thinfsi::fluid_parallel::follow(local, MPI_COMM_WORLD);
    return out;
  }
  const thinfsi::structure_service::CoupledRod rod(
      thinfsi::structure_service::rod_params_of(c, "flexible_short"));
  const coupling::InterfaceGeometry geometry = rod.interface();
  const coupling::Quadrature q = rod.quadrature();
  const coupling::PressureQuery query{
      q.points, q.normals, std::vector<double>(q.points.size() / 2, 0.5 * geometry.thickness), 0};
  thinfsi::fluid_parallel::LeaderFluid leader(local, MPI_COMM_WORLD);
  leader.set_interface(geometry);
  const double dt = leader.stable_dt();
  if (refuse) {
    const double t0 = local.solver().time();
    try {
      leader.advance(200 * dt);
      out.refusal = "(the step of 200 dt_CFL was not refused)";
    } catch (const coupling::CouplingError& e) {
      out.refusal = e.info().message;
    }
    out.deferred = local.solver().time() != t0;
  }
  out.step = leader.advance(dt);
  out.pressures = leader.set_interface_and_pressures(geometry, query);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, n = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  int failures = 0;
  try {
    const Outcome refused = run(true, n), straight = run(false, n);
    if (rank == 0) {
      auto check = [&](bool ok, const char* what) {
        if (ok) return;
        std::fprintf(stderr, "refused step on %d ranks: %s\n", n, what);
        ++failures;
      };
      const coupling::StepInfo &a = refused.step, &b = straight.step;
      check(same(a.time, b.time) && a.step == b.step, "the next step's time or number differs");
      check(same(a.residual, b.residual) && same(a.stable_dt, b.stable_dt),
            "the next step's residual or dt_CFL differs");
      check(same(a.totals, b.totals) && same(a.boundary_flux, b.boundary_flux),
            "the next step's totals or outflow differ");
      check(same(refused.pressures.p_plus, straight.pressures.p_plus) &&
                same(refused.pressures.p_minus, straight.pressures.p_minus),
            "the pressures after it differ");
      check(refused.refusal.find("RK stage 1") != std::string::npos &&
                refused.refusal.find("the flow is unchanged") != std::string::npos,
            ("the refusal does not name stage 1: " + refused.refusal).c_str());
      check(n == 1 || refused.deferred,
            "rank 0's block did not finish the refused step: the undo was not exercised");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d of %d: %s\n", rank, n, e.what());
    ++failures;
  }
  int any = failures;
  MPI_Allreduce(&failures, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0) std::printf("refused step on %d ranks: %s\n", n, any ? "FAILED" : "ok");
  MPI_Finalize();
  return any ? 1 : 0;
}
