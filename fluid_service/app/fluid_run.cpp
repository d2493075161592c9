// fluid_run: a standalone fluid run from a case file.
//
//   fluid_run CASE.textproto [--set key=value]... [--out DIR] [--threads N] [--quiet]
//
// Writes DIR/fields_NNNNNN.h5 + DIR/fields.xmf (open fields.xmf in ParaView), DIR/case.textproto
// (the case as run, overrides applied), DIR/summary.json and, with probes, DIR/probes.csv. Exit
// status: 0 done, 2 bad input, 3 the flow went non-physical, 130 interrupted (the last state is
// still written).
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "case_setup.hpp"
#include "common/case_file.hpp"
#include "common/cli.hpp"
#include "common/json_file.hpp"
#include "common/openmp_defaults.hpp"
#include "coupled_case.pb.h"
#include "fluid/exact_riemann.hpp"
#include "fluid/obstacles.hpp"
#include "probes.hpp"
#include "snapshot.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

struct Args {
  std::string case_path, out;
  std::vector<std::string> overrides;
  int threads = -1;
  bool quiet = false;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{
      "A standalone fluid run from a case file (thinfsi.FluidCase, text format). A coupled "
      "case (thinfsi.CoupledCase) runs with deploy/launch.sh.",
      "fluid_run"};
  thinfsi::common::cli::standard(app);
  app.add_option("case", a.case_path, "The case file")->required()->type_name("CASE.textproto");
  app.add_option("--set", a.overrides, "Override a case key (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--out", a.out, "Output folder (default: the case's output.directory)")
      ->type_name("DIR");
  app.add_option("--threads", a.threads,
                 "OpenMP threads (default: the case's; 0: the CPUs other programs leave free)")
      ->type_name("N")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_flag("--quiet", a.quiet, "No progress lines");
  app.footer(
      "Writes DIR/fields_NNNNNN.h5 + DIR/fields.xmf, DIR/case.textproto and DIR/summary.json.\n"
      "Exit status: 0 done, 2 bad input, 3 the flow went non-physical, 130 interrupted.");
  thinfsi::common::cli::parse(app, argc, argv);
  return a;
}

// Whether `path` holds a coupled case (which this program does not run).
bool is_coupled_case(const std::string& path) {
  thinfsi::CoupledCase c;
  try {
    thinfsi::common::load_text_proto(path, c);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

// L1 norm of the density error against the exact solution of the case's Riemann problem,
// averaged over the domain: meaningful while no wave has reached a boundary. Data that open a
// vacuum are measured against the exact vacuum solution (Toro 4.6), as solve_riemann() samples
// it. (The case's states were checked physical when it was read.)
double riemann_l1_error(const thinfsi::fluid_app::RiemannProblem& r,
                        const thinfsi::fluid::Solver& s) {
  const thinfsi::fluid::Grid& g = s.grid();
  const thinfsi::fluid::Primitive L = r.along_x ? r.left : thinfsi::fluid::swap_uv(r.left);
  const thinfsi::fluid::Primitive R = r.along_x ? r.right : thinfsi::fluid::swap_uv(r.right);
  const thinfsi::fluid::RiemannSolution exact = thinfsi::fluid::solve_riemann(L, R, s.gas());
  double sum = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double xi = (r.along_x ? g.xc(i) : g.yc(j)) - r.position;
      sum += std::abs(s.primitive(i, j).rho - exact.sample(xi / s.time(), s.gas()).rho);
    }
  return sum / (double(g.nx) * g.ny);
}

// 1 in solid cells, 0 in the fluid, for the snapshots.
std::vector<double> solid_field(const thinfsi::fluid::SolidCells& cells) {
  const thinfsi::fluid::Grid& g = cells.grid();
  std::vector<double> f(std::size_t(g.nx) * std::size_t(g.ny), 0.0);
  for (const auto& [i, j] : cells.solid_list())
    f[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] = 1.0;
  return f;
}

thinfsi::common::Json probe_summary(const thinfsi::fluid_app::ProbeRecorder& probes) {
  thinfsi::common::Json all = thinfsi::common::Json::object();
  for (std::size_t k = 0; k < probes.probes().size(); ++k) {
    const thinfsi::fluid_app::Probe& p = probes.probes()[k];
    const thinfsi::fluid_app::ProbeStats& s = probes.stats()[k];
    all[p.name] = {{"x", p.x},         {"y", p.y},          {"p_first", s.p_first},
                   {"p_max", s.p_max}, {"t_max", s.t_max},  {"p_min", s.p_min},
                   {"t_min", s.t_min}, {"p_last", s.p_last}};
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  // Idle OpenMP threads sleep unless the environment says otherwise (docs/running.md "Threads").
  thinfsi::common::wait_passively_unless_set(argv);
  const Args args = parse(argc, argv);
  thinfsi::fluid_app::FluidSetup setup;
  try {
    setup = thinfsi::fluid_app::load_fluid_case(args.case_path, args.overrides);
  } catch (const std::exception& e) {
    if (is_coupled_case(args.case_path)) {
      std::cerr << "fluid_run: " << args.case_path
                << " is a coupled case (thinfsi.CoupledCase): run it with deploy/launch.sh "
                << args.case_path << "\n";
      return 2;
    }
    std::cerr << "fluid_run: " << e.what() << "\n";
    return 2;
  }
  if (args.threads >= 0) setup.options.threads = args.threads;
  if (!args.out.empty()) setup.output_directory = args.out;
  if (setup.body) {
    std::cerr << "fluid_run: " << args.case_path
              << ": body: thin bodies are run by plate_run for now (the ghost fluid method is "
                 "not wired into fluid_run yet); remove the body section\n";
    return 2;
  }
  if (setup.options.threads == 0) {
    const thinfsi::common::ThreadChoice choice = thinfsi::common::default_threads();
    setup.options.threads = choice.threads;
    if (!args.quiet)
      std::printf(
          "fluid_run: %d OpenMP thread%s (%s; --threads N or OMP_NUM_THREADS=N to choose)\n",
          choice.threads, choice.threads == 1 ? "" : "s", choice.reason.c_str());
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto wall0 = std::chrono::steady_clock::now();
  try {
    thinfsi::fluid::Solver solver(setup.grid, setup.gas, setup.boundaries, setup.options);
    solver.set_initial(setup.initial);
    std::optional<thinfsi::fluid::ObstacleWalls> walls;
    std::vector<thinfsi::fluid_app::SnapshotSeries::Extra> extra;
    if (!setup.obstacles.empty()) {
      walls.emplace(solver,
                    thinfsi::fluid::SolidCells(setup.grid, setup.boundaries, setup.obstacles));
      walls->set_solid_state(solver.state());
      solver.set_stage_hook(&*walls);
      extra.push_back({"solid", solid_field(walls->cells())});
    }
    std::filesystem::create_directories(setup.output_directory);
    thinfsi::fluid_app::ProbeRecorder probes(setup.output_directory + "/probes.csv", setup.probes);
    probes.record(solver);
    thinfsi::fluid_app::write_file_atomic(
        setup.output_directory + "/case.textproto",
        thinfsi::fluid_app::fluid_case_text(args.case_path, args.overrides));
    thinfsi::fluid_app::SnapshotSeries snapshots(setup.output_directory);
    snapshots.write(solver, extra, 0);  // a new series, whatever the folder held
    const thinfsi::fluid::Conserved total0 = solver.totals();

    const double t_end = setup.stop.end_time > 0 ? setup.stop.end_time : INFINITY;
    const long max_steps = setup.stop.max_steps > 0 ? setup.stop.max_steps : -1;
    double next_output = setup.output_interval > 0 ? setup.output_interval : INFINITY;
    auto last_report = wall0;
    std::string ended = "end_time";
    while (solver.time() < t_end * (1 - 1e-14)) {
      if (max_steps >= 0 && solver.steps() >= max_steps) {
        ended = "max_steps";
        break;
      }
      if (g_stop) {
        ended = "interrupted";
        break;
      }
      double dt = solver.stable_dt();
      dt = std::min({dt, t_end - solver.time(), next_output - solver.time()});
      solver.step(dt);
      probes.record(solver);
      if (solver.time() >= next_output * (1 - 1e-14)) {
        snapshots.write(solver, extra);
        next_output += setup.output_interval;
      }
      const auto now = std::chrono::steady_clock::now();
      if (!args.quiet && now - last_report > std::chrono::seconds(2)) {
        std::printf("step %ld  t = %.6g  dt = %.3g\n", solver.steps(), solver.time(), dt);
        std::fflush(stdout);
        last_report = now;
      }
    }
    if (snapshots.count() == 1 || solver.time() < next_output - setup.output_interval)
      snapshots.write(solver, extra);
    probes.flush();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const thinfsi::fluid::Conserved total = solver.totals();
    thinfsi::common::Json js;
    js["case"] = setup.name;
    js["case_file"] = args.case_path;
    js["ended_by"] = ended;
    js["steps"] = solver.steps();
    js["time"] = solver.time();
    js["wall_seconds"] = wall;
    js["cells"] = long(setup.grid.nx) * setup.grid.ny;
    js["flux"] = std::string(thinfsi::fluid::flux_name(setup.options.flux));
    js["snapshots"] = snapshots.count();
    js["mass_change"] = total.rho - total0.rho;
    js["energy_change"] = total.E - total0.E;
    if (walls) js["solid_cells"] = walls->cells().count();
    if (!setup.probes.empty()) js["probes"] = probe_summary(probes);
    double l1 = NAN;
    if (setup.riemann && setup.obstacles.empty() && solver.time() > 0) {
      l1 = riemann_l1_error(*setup.riemann, solver);
      js["riemann_l1_density_error"] = l1;
    }
    thinfsi::common::write_json_file(setup.output_directory + "/summary.json", js);
    if (!args.quiet)
      std::printf("done: %ld steps to t = %.6g in %.2f s (%.3g cell-updates/s); results in %s\n",
                  solver.steps(), solver.time(), wall,
                  double(solver.steps()) * setup.grid.nx * setup.grid.ny / wall,
                  setup.output_directory.c_str());
    if (!args.quiet && std::isfinite(l1))
      std::printf("L1 density error against the exact Riemann solution: %.4g (mean over cells)\n",
                  l1);
    return ended == "interrupted" ? 130 : 0;
  } catch (const thinfsi::fluid::NonPhysicalState& e) {
    std::cerr << "fluid_run: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "fluid_run: " << e.what() << "\n";
    return 2;
  }
}
