// The run loop around the coupled step: held phase, outputs, history, progress.
#include "coordinator/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <stdexcept>

namespace thinfsi::coordinator {
namespace {

std::string output_name(const std::string& prefix, int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "_%05d", index);
  return prefix + buf;
}

class History {
 public:
  explicit History(const std::string& path) {
    if (path.empty()) return;
    out_.open(path);
    if (!out_) throw std::runtime_error("cannot write the history file " + path);
    out_ << "phase,step,time,dt,dt_fluid,dt_b,dt_structure,limiter,max_speed,residual,"
            "kinetic,strain,external_work,step_seconds,messaging_seconds\n"
         << std::setprecision(10);
  }
  void add(const char* phase, const StepRecord& r) {
    if (!out_.is_open()) return;
    out_ << phase << ',' << r.step << ',' << r.time << ',' << r.dt << ',' << r.dt_fluid << ','
         << r.dt_b << ',' << r.dt_structure << ',' << limiter_name(r.limiter) << ',' << r.max_speed
         << ',' << r.residual << ',' << r.energies.kinetic << ',' << r.energies.strain << ','
         << r.energies.external_work << ',' << r.step_seconds << ',' << r.messaging_seconds << '\n';
  }

 private:
  std::ofstream out_;
};

void report(std::ostream& progress, const char* phase, const StepRecord& r, const RunSummary& s) {
  progress << phase << " step " << r.step << "  t = " << std::setprecision(6) << r.time
           << "  dt = " << r.dt << " (" << limiter_name(r.limiter)
           << ")  max|v_S| = " << r.max_speed << "  messaging " << std::setprecision(3)
           << 100.0 * s.messaging_fraction() << " %" << std::endl;
}

bool stop_requested(const RunOptions& o) {
  return o.stop && o.stop->load();
}

}  // namespace

RunSummary run(CoupledRun& coupled, const RunOptions& options, std::ostream& progress) {
  RunSummary summary;
  History history(options.history_path);
  const auto every = std::max<std::int64_t>(1, options.progress_every);

  // The held phase: the structure fixed and at rest, the fluid stepped towards a steady state.
  if (options.hold.enabled) {
    if (options.hold.max_time <= 0.0 && options.hold.max_steps <= 0 &&
        options.hold.tolerance <= 0.0) {
      throw std::invalid_argument(
          "the held phase has no end: give it a maximum time, a maximum number of steps or a "
          "residual tolerance (HoldOptions max_time, max_steps, tolerance)");
    }
    double t_held = 0.0;
    for (;;) {
      if (stop_requested(options)) return summary.stopped = true, summary;
      if (options.hold.max_time > 0.0 && t_held >= options.hold.max_time) break;
      if (options.hold.max_steps > 0 && summary.held_steps >= options.hold.max_steps) break;
      const double t_stop = options.hold.max_time > 0.0 ? options.hold.max_time : cosim::kInfinity;
      StepRecord r = coupled.held_step(t_stop, t_held);
      t_held = r.time;
      ++summary.held_steps;
      summary.step_seconds += r.step_seconds;
      summary.messaging_seconds += r.messaging_seconds;
      history.add("held", r);
      if (summary.held_steps % every == 0) report(progress, "held", r, summary);
      if (options.hold.tolerance > 0.0 && r.residual < options.hold.tolerance) {
        progress << "held phase steady after " << summary.held_steps << " steps (residual "
                 << r.residual << " < " << options.hold.tolerance << ")" << std::endl;
        break;
      }
    }
  }

  // The coupled phase (Algorithm 1), with outputs at t = k * output_interval.
  int output_index = 0;
  auto write_output = [&] {
    if (options.output_prefix.empty()) return;
    const cosim::Output o{output_name(options.output_prefix, output_index++), coupled.time(),
                          coupled.steps()};
    coupled.fluid().output(o);
    coupled.structure().output(o);
  };
  write_output();
  const double eps = 1e-12 * std::max(1.0, std::abs(options.t_end));
  while (coupled.time() < options.t_end - eps) {
    if (stop_requested(options)) return summary.stopped = true, summary;
    if (options.max_steps > 0 && summary.steps >= options.max_steps) break;
    double t_stop = options.t_end;
    if (options.output_interval > 0.0) {
      const double k = std::floor((coupled.time() + eps) / options.output_interval) + 1.0;
      t_stop = std::min(t_stop, k * options.output_interval);
    }
    StepRecord r = coupled.step(t_stop);
    ++summary.steps;
    summary.time = r.time;
    summary.step_seconds += r.step_seconds;
    summary.messaging_seconds += r.messaging_seconds;
    history.add("coupled", r);
    if (summary.steps % every == 0) report(progress, "coupled", r, summary);
    if (r.time == t_stop && options.output_interval > 0.0 && r.time < options.t_end - eps) {
      write_output();
    }
  }
  write_output();
  summary.time = coupled.time();
  return summary;
}

}  // namespace thinfsi::coordinator
