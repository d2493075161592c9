// structure_run: the standalone rod. Reads a case (proto/rod_case.proto, text format), runs it
// with the prescribed load, writes HDF5 (docs/rod.md, "Standalone run").
//
//   structure_run CASE.textproto [--set key=value]... [--output PATH]
//
// Exit status: 0 done, 2 bad input, 3 Newton-Raphson failed (the file then holds the steps so far
// and the attribute status = "failed: ...").
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/case_file.hpp"
#include "common/cli.hpp"
#include "common/h5.hpp"
#include "rod_case.hpp"

namespace {

struct Args {
  std::string case_path, output;
  std::vector<std::string> overrides;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{
      "The standalone rod: runs a case (thinfsi.RodCase, text format) with its prescribed "
      "load and writes HDF5 (docs/rod.md, \"Standalone run\").",
      "structure_run"};
  thinfsi::common::cli::standard(app);
  app.add_option("case", a.case_path, "The case file")->required()->type_name("CASE.textproto");
  app.add_option("--set", a.overrides, "Override a case key (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--output", a.output, "The HDF5 file (default: the case's output.path)")
      ->type_name("PATH");
  app.footer(
      "Exit status: 0 done, 2 bad input, 3 Newton-Raphson failed (the file then holds the steps so "
      "far and the attribute status = \"failed: ...\").");
  thinfsi::common::cli::parse(app, argc, argv);
  return a;
}

struct Record {
  std::vector<double> time, x, v, kinetic, membrane, bending;
  std::vector<long long> iterations;
  void add(const thinfsi::rod::Rod& rod, int its) {
    time.push_back(rod.time());
    x.insert(x.end(), rod.positions().begin(), rod.positions().end());
    v.insert(v.end(), rod.velocities().begin(), rod.velocities().end());
    kinetic.push_back(rod.kinetic_energy());
    membrane.push_back(rod.membrane_energy());
    bending.push_back(rod.bending_energy());
    iterations.push_back(its);
  }
};

void write(const thinfsi::rod_app::RodSetup& s, const thinfsi::rod::Rod& rod, const Record& r,
           const std::string& status) {
  thinfsi::common::H5Writer h5(s.output_path);
  const size_t n = r.time.size(), nodes = size_t(rod.num_nodes());
  h5.write("time", r.time, {n});
  h5.write("positions", r.x, {n, nodes, 3});  // x, y, theta of each node
  h5.write("velocities", r.v, {n, nodes, 3});
  h5.write("energy/kinetic", r.kinetic, {n});
  h5.write("energy/membrane", r.membrane, {n});
  h5.write("energy/bending", r.bending, {n});
  h5.write_int("newton_iterations", r.iterations, {n});
  std::vector<double> ref;
  for (const thinfsi::rod::Vec2& p : s.params.nodes)
    ref.push_back(p.x), ref.push_back(p.y);
  h5.write("reference", ref, {nodes, 2});
  h5.write_attr("/", "case", s.case_text);
  h5.write_attr("/", "status", status);
  h5.write_attr("/", "dt", s.dt);
  h5.write_attr("/", "thickness", s.params.section.thickness);
  h5.commit();
}

}  // namespace

int main(int argc, char** argv) {
  Args a = parse(argc, argv);
  if (!a.output.empty()) {  // as a text-format string: a quote or a backslash escaped
    std::string quoted;
    for (const char ch : a.output)
      quoted += (ch == '"' || ch == '\\') ? std::string{'\\', ch} : std::string{ch};
    a.overrides.push_back("output.path=\"" + quoted + "\"");
  }

  thinfsi::rod_app::RodSetup s;
  try {
    s = thinfsi::rod_app::load_rod_case(a.case_path, a.overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "structure_run: %s\n", e.what());
    return 2;
  }

  thinfsi::rod::Rod rod(s.params);
  const int nq = rod.num_quadrature_points(), nd = rod.num_dofs();
  std::vector<double> p_plus(nq, 0.0), p_minus(nq, 0.0), nodal(nd, 0.0);
  auto apply_load = [&](double t) {  // the load at the start of the step, held over it
    const double f = s.load.factor(t);
    std::fill(p_minus.begin(), p_minus.end(), f * s.load.pressure_difference);
    rod.set_face_pressures(p_plus, p_minus);
    nodal[nd - 3] = f * s.load.tip_force.x;
    nodal[nd - 2] = f * s.load.tip_force.y;
    nodal[nd - 1] = f * s.load.tip_moment;
    rod.set_nodal_forces(nodal);
  };
  apply_load(0.0);
  rod.initialize_acceleration();

  const long steps = std::lround(std::ceil(s.end_time / s.dt - 1e-9));
  Record rec;
  rec.add(rod, 0);
  int max_its = 0;
  std::string status = "done";
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 1; n <= steps; ++n) {
    apply_load(rod.time());
    int its = 0;
    try {
      its = rod.advance(std::min(s.dt, s.end_time - rod.time())).iterations;
    } catch (const thinfsi::rod::ConvergenceError& e) {
      status = std::string("failed: ") + e.what();
      std::fprintf(stderr, "structure_run: %s\n", e.what());
      break;
    }
    max_its = std::max(max_its, its);
    if (n % s.output_interval == 0 || n == steps) rec.add(rod, its);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    write(s, rod, rec, status);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "structure_run: writing %s: %s\n", s.output_path.c_str(), e.what());
    return 2;
  }
  const auto x = rod.positions();
  std::printf(
      "%s: %s at t = %.6g s; <= %d Newton iterations per step; %.3f s wall\n"
      "  last node (x, y, theta) = (%.6f, %.6f, %.4f); energies K %.4g, membrane %.4g, "
      "bending %.4g J; wrote %s (%zu records)\n",
      s.name.c_str(), status == "done" ? "done" : "FAILED", rod.time(), max_its, wall, x[nd - 3],
      x[nd - 2], x[nd - 1], rod.kinetic_energy(), rod.membrane_energy(), rod.bending_energy(),
      s.output_path.c_str(), rec.time.size());
  return status == "done" ? 0 : 3;
}
