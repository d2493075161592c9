// fluid_service: the fluid of a coupled case behind the coupling protocol (docs/protocol.md).
//
//   fluid_service --case CASE.textproto [--set key=value]... [--threads N]
//                 [--endpoint E] [--endpoint-file F] [--idle-timeout S] [--allow-remote]
//                 [--io-cpu N] [--process-grid PxQ]
//
// Reads the fluid part of a thinfsi.CoupledCase, binds E (a free loopback port by default),
// serves until SHUTDOWN, SIGINT or SIGTERM. Started by mpirun on N ranks, rank 0 serves and the
// grid's rows are shared among the ranks (fluid_service/parallel/, docs/running.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "common/case_checks.hpp"
#include "common/case_digest.hpp"
#include "common/case_file.hpp"
#include "common/case_security.hpp"
#include "common/cli.hpp"
#include "common/openmp_defaults.hpp"
#include "coupled_case.pb.h"
#include "coupling/service_main.hpp"
#include "fluid_model.hpp"
#include "mpi_session.hpp"
#include "mpi_team.hpp"
#include "process_grid.hpp"
#include "ranks.hpp"

namespace {

// The first structure's reference centerline in cells of the grid (its extents, its length and
// its thickness), for the default process grid; none when the case gives no centerline.
thinfsi::fluid_parallel::RodCells rod_cells(const thinfsi::CoupledCase& c,
                                            const thinfsi::fluid::Grid& g) {
  const thinfsi::CoupledCase::Structure& s =
      c.structures_size() > 0 ? c.structures(0) : c.structure();
  std::vector<std::array<double, 2>> points;
  if (s.geometry().has_straight()) {
    const auto& st = s.geometry().straight();
    points = {{st.start().x(), st.start().y()}, {st.end().x(), st.end().y()}};
  } else {
    for (const auto& p : s.geometry().polyline().points())
      points.push_back({p.x(), p.y()});
  }
  thinfsi::fluid_parallel::RodCells rod;
  if (points.size() < 2) return rod;
  double x0 = points[0][0], x1 = x0, y0 = points[0][1], y1 = y0;
  rod.angle = std::atan(1.0);  // 45 degrees: the farthest from both axes
  for (std::size_t k = 0; k < points.size(); ++k) {
    x0 = std::min(x0, points[k][0]), x1 = std::max(x1, points[k][0]);
    y0 = std::min(y0, points[k][1]), y1 = std::max(y1, points[k][1]);
    if (k == 0) continue;
    const double dx = std::abs(points[k][0] - points[k - 1][0]) / g.dx;
    const double dy = std::abs(points[k][1] - points[k - 1][1]) / g.dy;
    rod.length += std::hypot(dx, dy);
    rod.angle = std::min(rod.angle, std::atan2(std::min(dx, dy), std::max(dx, dy)));
  }
  rod.width = (x1 - x0) / g.dx, rod.height = (y1 - y0) / g.dy;
  rod.thickness = s.section().thickness() / std::max(g.dx, g.dy);
  return rod;
}

// --process-grid, or the split the cost model weighs by the rod, or MPI_Dims_create's.
std::array<int, 2> chosen_process_grid(std::array<int, 2> given, int ranks,
                                       const thinfsi::CoupledCase& c,
                                       const thinfsi::fluid::Grid& g) {
  if (given[0] > 0) return given;
  const thinfsi::fluid_parallel::RodCells rod = rod_cells(c, g);
  if (rod.length > 0)
    if (const auto weighed = thinfsi::fluid_parallel::weighed_process_grid(ranks, g.nx, g.ny, rod,
                                                                           thinfsi::fluid::kHalo))
      return *weighed;
  return thinfsi::fluid_parallel::choose_process_grid(given, ranks, g.nx, g.ny);
}

// Each rank checks that what it stores fits in its host's memory (its block, and on rank 0 the
// gather of a snapshot); every rank stops when one does not. The first such rank says why.
void check_rank_memory(thinfsi::fluid_parallel::MpiTeam& team, const thinfsi::fluid::Grid& g,
                       const std::string& origin) {
  std::string error;
  try {
    thinfsi::common::require_memory(
        thinfsi::fluid_app::fluid_rank_memory(g.nx, g.ny, team.col_end() - team.col_begin(),
                                              team.row_end() - team.row_begin(), team.rank()),
        thinfsi::common::available_memory_bytes(), origin);
  } catch (const thinfsi::common::CaseError& e) {
    error = e.what();
  }
  // the largest of size - rank over the ranks that failed: the first of them
  const double first = team.max(error.empty() ? 0.0 : double(team.size() - team.rank()));
  if (first == 0) return;
  const int r = team.size() - int(first);
  if (r == 0) throw std::invalid_argument(error);  // rank 0 prints it
  if (team.rank() == r) std::cerr << "fluid_service: fluid rank " << r << ": " << error << "\n";
  throw std::invalid_argument("fluid rank " + std::to_string(r) + " of " +
                              std::to_string(team.size()) +
                              " does not fit in its host's memory (its message above)");
}

}  // namespace

int main(int argc, char** argv) {
  // Idle OpenMP threads sleep unless the environment says otherwise (a new execution when it
  // does not: libgomp reads its settings before main()).
  thinfsi::common::wait_passively_unless_set(argv);
  thinfsi::fluid_parallel::MpiSession mpi(argc, argv);
  namespace coupling = thinfsi::coupling;
  CLI::App app{
      "The fluid of a coupled case (thinfsi.CoupledCase) behind the coupling protocol "
      "(docs/protocol.md): binds the endpoint, serves until SHUTDOWN, SIGINT or SIGTERM.",
      "fluid_service"};
  thinfsi::common::cli::standard(app);
  std::string case_path;
  std::vector<std::string> overrides;
  int threads = -1;
  app.add_option("--case", case_path, "The coupled case")->required()->type_name("CASE.textproto");
  app.add_option("--set", overrides, "Override a case key (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--threads", threads,
                 "OpenMP threads (default: the case's; 0: the CPUs other programs leave free)")
      ->type_name("N")
      ->check(thinfsi::common::cli::at_least(0));
  std::string process_grid;
  app.add_option("--process-grid", process_grid,
                 "Under mpirun: blocks along x times blocks along y (default: the split the cost "
                 "model of docs/performance.md weighs by the structure's extent)")
      ->type_name("PxQ");
  app.footer("Exit status: 0 stopped cleanly, 1 failed while serving, 2 bad input.");
  coupling::ServiceCommandLine args = coupling::parse_service_command_line(app, argc, argv);
  std::unique_ptr<thinfsi::fluid_service::CoupledFluid> model;
  std::unique_ptr<thinfsi::fluid_parallel::MpiTeam> team;
  try {
    const std::array<int, 2> given =
        thinfsi::fluid_parallel::parse_process_grid(process_grid, mpi.size());
    thinfsi::CoupledCase c;
    thinfsi::common::load_text_proto(case_path, c);
    for (const auto& o : overrides)
      thinfsi::common::apply_override(c, o);
    args.case_digest = thinfsi::common::case_digest(c);  // compared in the handshake
    const thinfsi::common::SocketSecurity security =
        thinfsi::common::socket_security(c, args.curve_keys, args.max_message_bytes);
    args.curve_keys = security.curve_keys;
    args.max_message_bytes = security.max_message_bytes;
    // (on several ranks, each checks the memory of what it stores once its block is known)
    thinfsi::fluid_app::FluidSetup setup =
        thinfsi::fluid_app::fluid_setup_from(c, case_path, mpi.size() == 1);
    if (threads >= 0) setup.options.threads = threads;
    if (setup.options.threads == 0) {
      const thinfsi::common::ThreadChoice choice = thinfsi::common::default_threads();
      setup.options.threads = choice.threads;
      if (mpi.rank() == 0)
        std::cerr << "fluid_service: " << choice.threads << " OpenMP thread"
                  << (choice.threads == 1 ? "" : "s") << " (" << choice.reason
                  << "; --threads N or OMP_NUM_THREADS=N to choose)\n";
    }
    if (mpi.size() > 1)
      team = std::make_unique<thinfsi::fluid_parallel::MpiTeam>(
          MPI_COMM_WORLD, setup.grid.nx, setup.grid.ny,
          chosen_process_grid(given, mpi.size(), c, setup.grid),
          thinfsi::fluid_parallel::Periodic{
              setup.boundaries.left.kind == thinfsi::fluid::BcKind::kPeriodic,
              setup.boundaries.bottom.kind == thinfsi::fluid::BcKind::kPeriodic});
    if (team) check_rank_memory(*team, setup.grid, case_path);
    model = std::make_unique<thinfsi::fluid_service::CoupledFluid>(setup, team.get());
  } catch (const std::exception& e) {
    if (mpi.rank() == 0) std::cerr << "fluid_service: " << e.what() << "\n";
    return 2;  // every rank reads the same case and fails the same way
  }
  if (mpi.size() == 1) return coupling::run_service(*model, args);
  if (mpi.rank() != 0) {
    try {
      thinfsi::fluid_parallel::follow(*model, MPI_COMM_WORLD);
    } catch (const std::exception& e) {  // a call's error that no gather or agreement could take
      std::cerr << "fluid rank " << mpi.rank() << " of " << mpi.size() << ": " << e.what()
                << " (stopping every rank)\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return 0;
  }
  thinfsi::fluid_parallel::LeaderFluid leader(*model, MPI_COMM_WORLD);
  return coupling::run_service(leader, args);
}
