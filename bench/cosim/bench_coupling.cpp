// The baseline of the messaging target: a coupled case's steps in ONE process, calling
// the same model classes the services wrap (thinfsi::fluid_service::CoupledFluid,
// structure_service:: CoupledRod) in the order of CoupledRun::held_step / CoupledRun::step
// (docs/method.md section 0, the paper's Algorithm 1), with the coordinator's own dt functions.
// What a run through the services costs on top of this is the messaging
// (scripts/bench_messaging.sh, docs/performance.md "Messaging").
//
//   bench_coupling --case cases/flexible.textproto [--held N] [--coupled M] [--skip K]
//                  [--threads T] [--set key=value]... [--history FILE]
//
// Runs N held steps (default: the case's hold.max_steps, else 200; fewer if the case's hold ends
// first), then M coupled steps (default: the case's max_steps, else 200), and prints the
// mean and median wall time per step of each phase, leaving out the first K steps of each
// (default 10). --history writes phase, step, dt, step_seconds per step (dt with every bit, to
// check that the service run took the same steps). No outputs, checkpoints or history during the
// steps: only the solvers' work. OpenMP settings (OMP_WAIT_POLICY, ...) come from the environment,
// as for fluid_service.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "case_setup.hpp"
#include "common/case_file.hpp"
#include "common/cli.hpp"
#include "coordinator/coupled_step.hpp"
#include "coupled_case.pb.h"
#include "fluid_model.hpp"
#include "rod_model.hpp"

namespace {

namespace coupling = thinfsi::coupling;
namespace coord = thinfsi::coordinator;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string case_path;
  std::vector<std::string> overrides;
  long held = -1, coupled = -1, skip = 10;  // -1: the case's hold.max_steps / max_steps, or 200
  int threads = -1;
  std::string history;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{
      "A coupled case's steps in one process, through the models the services wrap: the "
      "baseline of the messaging overhead (docs/performance.md \"Messaging\").",
      "bench_coupling"};
  thinfsi::common::cli::standard(app);
  app.add_option("--case", a.case_path, "The coupled case")
      ->required()
      ->type_name("CASE.textproto");
  app.add_option("--set", a.overrides, "Override a case key (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--held", a.held, "Held steps (default: the case's hold.max_steps, else 200)")
      ->type_name("N")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--coupled", a.coupled, "Coupled steps (default: the case's max_steps, else 200)")
      ->type_name("M")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--skip", a.skip, "Leave out the first K steps of each phase (default 10)")
      ->type_name("K")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--threads", a.threads, "Fluid threads (0: all cores; default: the case's)")
      ->type_name("T")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--history", a.history, "Write phase, step, dt, step_seconds per step here")
      ->type_name("FILE");
  thinfsi::common::cli::parse(app, argc, argv);
  return a;
}

struct Row {
  const char* phase;
  long step;
  double dt, seconds;
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Mean and median of the step times of one phase, without its first `skip` steps.
void report(const std::vector<Row>& rows, const char* phase, long skip) {
  std::vector<double> s;
  long k = 0;
  for (const Row& r : rows)
    if (std::string(r.phase) == phase && k++ >= skip) s.push_back(r.seconds);
  if (s.empty()) {
    std::printf("%-8s no steps after the first %ld\n", phase, skip);
    return;
  }
  double sum = 0;
  for (double v : s)
    sum += v;
  std::sort(s.begin(), s.end());
  std::printf("%-8s steps %4zu  mean %.4f ms  median %.4f ms  min %.4f ms\n", phase, s.size(),
              1e3 * sum / double(s.size()), 1e3 * s[s.size() / 2], 1e3 * s.front());
}

int run(const Args& a) {
  thinfsi::CoupledCase c;
  thinfsi::common::load_text_proto(a.case_path, c);
  for (const std::string& o : a.overrides)
    thinfsi::common::apply_override(c, o);
  thinfsi::fluid_app::FluidSetup setup = thinfsi::fluid_app::fluid_setup_from(c, a.case_path);
  if (a.threads >= 0) setup.options.threads = a.threads;
  thinfsi::fluid_service::CoupledFluid fluid(setup);
  thinfsi::structure_service::CoupledRod rod(
      thinfsi::structure_service::rod_params_of(c, a.case_path + " (structure)"));
  const coupling::FluidGridInfo grid = *fluid.info().fluid;
  auto state = [&] {
    return coupling::InterfaceState{rod.interface(), rod.quadrature(), rod.dt_limit()};
  };
  coupling::InterfaceState interface = state();
  std::vector<Row> rows;

  // Held phase (CoupledRun::held_step): the rod at rest where it is; SET_INTERFACE,
  // REQUEST_PRESSURE (the held rod's load, for the history), ADVANCE.
  double dt_fluid = 0.0, t_held = 0.0;
  const double t_hold_end = c.hold().max_time() > 0.0 ? c.hold().max_time() : coupling::kInfinity;
  const auto or_default = [](long given, long from_case) {
    return given >= 0 ? given : from_case > 0 ? from_case : 200;
  };
  const long held = c.hold().enabled() ? or_default(a.held, long(c.hold().max_steps())) : 0;
  const long coupled = or_default(a.coupled, long(c.max_steps()));
  coupling::InterfaceGeometry at_rest = interface.geometry;
  std::fill(at_rest.velocities.begin(), at_rest.velocities.end(), 0.0);
  for (long n = 0; n < held && t_held < t_hold_end; ++n) {
    const auto t0 = Clock::now();
    fluid.set_interface(at_rest);
    (void)coord::integrate_load(interface.quadrature,
                                fluid.pressures(coord::pressure_query(interface)));
    if (!(dt_fluid > 0.0)) dt_fluid = fluid.stable_dt();
    const double dt = std::min(dt_fluid, t_hold_end - t_held);
    const coupling::StepInfo s = fluid.advance(dt);
    dt_fluid = s.stable_dt;
    t_held += dt;
    rows.push_back({"held", n + 1, dt, seconds_since(t0)});
    if (c.hold().tolerance() > 0.0 && s.residual < c.hold().tolerance()) break;
  }

  // Coupled phase (CoupledRun::step), with t_stop at the output times as in the run loop.
  const double t_end = c.end_time(), interval = c.output().interval();
  const double eps = 1e-12 * std::max(1.0, std::abs(t_end));
  double time = 0.0;
  for (long n = 0; n < coupled && time < t_end - eps; ++n) {
    double t_stop = t_end;
    if (interval > 0.0)
      t_stop = std::min(t_stop, (std::floor((time + eps) / interval) + 1.0) * interval);
    const auto t0 = Clock::now();
    fluid.set_interface(interface.geometry);  // 1. boundary conditions
    const coupling::Pressures p = fluid.pressures(coord::pressure_query(interface));
    if (!(dt_fluid > 0.0)) dt_fluid = fluid.stable_dt();
    const double dt = std::min({dt_fluid, coord::boundary_dt(interface.geometry, grid.dx, grid.dy),
                                interface.dt_limit, t_stop - time});  // 2. time step
    rod.set_pressures(p);                                             // 3. advance both
    rod.advance(dt);
    interface = state();
    (void)rod.energies();
    dt_fluid = fluid.advance(dt).stable_dt;
    time = coord::next_time(time, dt, t_stop);
    rows.push_back({"coupled", n + 1, dt, seconds_since(t0)});
  }

  std::printf("in one process: %s, %d x %d cells, fluid threads %s\n", a.case_path.c_str(), grid.nx,
              grid.ny, a.threads >= 0 ? std::to_string(a.threads).c_str() : "(case)");
  report(rows, "held", a.skip);
  report(rows, "coupled", a.skip);
  if (!a.history.empty()) {
    std::ofstream out(a.history);
    out << "phase,step,dt,step_seconds\n";
    char dt[32];  // as the coordinator's history writes it (std::to_chars: every bit)
    for (const Row& r : rows) {
      *std::to_chars(dt, dt + sizeof dt - 1, r.dt).ptr = '\0';
      out << r.phase << ',' << r.step << ',' << dt << ',' << r.seconds << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + a.history);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const thinfsi::common::CaseError& e) {  // a case file that does not parse
    std::cerr << "bench_coupling: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // a case the models refuse
    std::cerr << "bench_coupling: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_coupling: " << e.what() << "\n";
    return 1;
  }
}
