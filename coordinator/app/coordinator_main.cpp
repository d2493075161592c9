// coordinator: drives a coupled case over the protocol (docs/method.md section 0).
//
//   coordinator --case CASE.textproto --fluid ENDPOINT --structure ENDPOINT [--structure ...]
//               [--set key=value]... [--out DIR] [--max-steps N] [--resume] [--record] [--quiet]
//               [--curve-keys DIR]
//               (coordinator --help lists every option)
//
// The services must already be serving their endpoints (deploy/launch.sh starts everything); a
// case with several structures (`structures`) takes one --structure per structure, in its order.
// Writes DIR/case.textproto (the merged case, every --set applied), DIR/history.csv and
// DIR/summary.json, asks the services for their outputs and for checkpoints (every
// output.checkpoint_interval and at every clean stop; --resume continues from the last one). The
// output folder must be empty or the run's own (coordinator/output_dir.hpp); --overwrite removes a
// previous run's files from it, --prepare-out only readies it (for the launcher) and exits.
// --record: every message of the run, both ways, into DIR/messages.rec (docs/recording.md).
// --parent-pid: the process that started this one (the launcher); when it dies the run stops as on
// Ctrl-C. Exit status: 0 done, 2 bad input (a damaged checkpoint, or a service that parsed another
// case, included), 3 a service failed or went away, 4 a result file could not be written (a full
// disk), 130 interrupted (SIGINT, SIGTERM, the parent gone).
#include <sys/prctl.h>
#include <unistd.h>
#include <zmq.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "case_check.hpp"
#include "common/case_digest.hpp"
#include "common/case_file.hpp"
#include "common/case_security.hpp"
#include "common/cli.hpp"
#include "common/file_write.hpp"
#include "common/json_file.hpp"
#include "coordinator/checkpoints.hpp"
#include "coordinator/explicit_staggered.hpp"
#include "coordinator/history.hpp"
#include "coordinator/implicit_scheme.hpp"
#include "coordinator/output_dir.hpp"
#include "coordinator/run.hpp"
#include "coupled_case.pb.h"
#include "coupling/curve.hpp"
#include "coupling/recording.hpp"
#include "figures.hpp"
#include "history_h5.hpp"
#include "probe_summary.hpp"
#include "structures.hpp"

namespace {

namespace coupling = thinfsi::coupling;
namespace coord = thinfsi::coordinator;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

struct Args {
  std::string case_path, fluid, out, curve_keys;
  std::vector<std::string> structures;  // one endpoint per structure, in the case's order
  std::vector<std::string> overrides;
  long max_steps = -1;
  bool quiet = false;
  bool describe = false;
  bool resume = false;
  bool basic_protocol = false;
  bool overwrite = false;
  bool prepare_out = false;
  bool record = false;
  bool fluid_elsewhere = false;
  long parent_pid = 0;
  double keep_alive = 20.0;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{
      "Drives a coupled case over the coupling protocol: the fluid and structure services "
      "must already serve their endpoints (deploy/launch.sh starts everything).",
      "coordinator"};
  thinfsi::common::cli::standard(app);
  app.add_option("--case", a.case_path, "The coupled case (thinfsi.CoupledCase, text format)")
      ->required()
      ->type_name("CASE.textproto");
  app.add_option("--fluid", a.fluid, "The fluid service's endpoint")->type_name("ENDPOINT");
  app.add_option("--structure", a.structures,
                 "The structure service's endpoint (repeat it for each structure of a case with "
                 "several, in the case's order)")
      ->type_name("ENDPOINT")
      ->allow_extra_args(false);
  app.add_option("--set", a.overrides, "Override a case key (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--out", a.out, "Output folder (default: the case's, or runs/<name>)")
      ->type_name("DIR");
  app.add_option("--max-steps", a.max_steps, "Stop the coupled phase after N steps")
      ->type_name("N")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_flag("--resume", a.resume, "Continue from the last checkpoint in the output folder");
  app.add_flag("--overwrite", a.overwrite,
               "Remove a previous run's files from the output folder first (other files stay)");
  app.add_flag("--prepare-out", a.prepare_out,
               "Only check and ready the output folder, then exit (for the launcher)");
  app.add_option("--parent-pid", a.parent_pid,
                 "The process that started this one: when it dies, stop as on Ctrl-C")
      ->type_name("PID")
      ->check(thinfsi::common::cli::parent_pid());
  app.add_option("--keep-alive", a.keep_alive,
                 "During the held phase, ask each structure service for its interface every S "
                 "seconds so that its --idle-timeout does not end it (0: never; default 20)")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--curve-keys", a.curve_keys,
                 "Encrypt with CURVE using DIR's coordinator key (thinfsi-keys DIR; default: the "
                 "case's security.curve_keys; docs/security.md)")
      ->type_name("DIR");
  app.add_flag("--record", a.record,
               "Write every message of the run (both ways, with times) to DIR/messages.rec "
               "(docs/recording.md; a resumed run's replaces the earlier one)");
  app.add_flag("--fluid-elsewhere", a.fluid_elsewhere,
               "The fluid service runs on other hosts (launch.sh --hostfile): the memory check of "
               "the case counts the rods only, the fluid's ranks check their own");
  app.add_flag("--quiet", a.quiet, "No progress lines");
  app.add_flag("--basic-protocol", a.basic_protocol,
               "None of the protocol extensions (docs/protocol.md section 5)");
  app.add_flag("--describe", a.describe,
               "Print what the launcher needs to know of the case (key=value lines) and exit");
  app.footer(
      "Writes DIR/history.csv, DIR/history.h5 and DIR/summary.json; the services write the fields "
      "and checkpoints.\nExit status: 0 done, 2 bad input, 3 a service failed or went away, 4 a "
      "result file could not be written, 130 "
      "interrupted.");
  thinfsi::common::cli::parse(app, argc, argv);
  if (a.resume && a.overwrite)
    thinfsi::common::cli::fail(
        app, "--resume continues the run in the folder, --overwrite removes it: give one");
  if (!a.describe && !a.prepare_out && (a.fluid.empty() || a.structures.empty()))
    thinfsi::common::cli::fail(app,
                               "--fluid and --structure endpoints are required (or --describe)");
  return a;
}

// For the launcher: which structure service the case names, its command-line options for the
// structure's geometry, the output folder and the analysis the case gets at the end, as key=value
// lines.
// Structure k's keys for the launcher: solver, structure_args and mass_per_length, with `suffix`
// ("" for the first, "_<k>" for the others).
void describe_structure(const thinfsi::CoupledCase::Structure& st, const std::string& suffix) {
  const std::string solver = st.solver().empty() ? "rod" : st.solver();
  std::cout << "solver" << suffix << "=" << solver << "\n";
  std::ostringstream g;
  g.precision(17);
  const auto& geo = st.geometry();
  if (geo.has_straight()) {
    const auto& s = geo.straight();
    g << "--line " << s.start().x() << "," << s.start().y() << "," << s.end().x() << ","
      << s.end().y() << " --nodes " << std::max(1, s.n_elements()) + 1;
  } else {
    g << "--points ";
    for (int k = 0; k < geo.polyline().points_size(); ++k)
      g << (k ? "," : "") << geo.polyline().points(k).x() << "," << geo.polyline().points(k).y();
  }
  g << " --thickness " << st.section().thickness();
  if (solver == "rigid" && st.rigid().motion() == "free") {
    const auto& r = st.rigid();
    g << " --motion free --mass-per-length " << r.mass_per_length() << " --velocity "
      << r.velocity().x() << "," << r.velocity().y();
    if (r.direction().x() != 0.0 || r.direction().y() != 0.0)
      g << " --direction " << r.direction().x() << "," << r.direction().y();
  }
  std::cout << "structure_args" << suffix << "=" << g.str() << "\n"
            << "mass_per_length" << suffix << "=" << st.material().density() * st.section().area()
            << "\n";
}

// For the launcher: which structure service the case names, its command-line options for the
// structure's geometry, the output folder and the analysis the case gets at the end, as key=value
// lines. A case with several structures adds structures=N and, for each k >= 1, the same keys
// with the suffix _<k>, and name_<k> for every k.
int describe(const thinfsi::CoupledCase& c, const std::string& out) {
  const int n = thinfsi::rod_app::structure_count(c, "");
  const auto& st = n > 1 || c.structures_size() ? c.structures(0) : c.structure();
  const std::string solver = st.solver().empty() ? "rod" : st.solver();
  describe_structure(st, "");
  std::cout << "out=" << out << "\n";
  if (c.structures_size() > 0) {
    std::cout << "structures=" << n << "\n";
    for (int k = 0; k < n; ++k) {
      if (k > 0) describe_structure(c.structures(k), "_" + std::to_string(k));
      std::cout << "name_" << k << "=" << thinfsi::rod_app::structure_name(c.structures(k), k)
                << "\n";
    }
  }
  // A rod held and then released (the paper's flexible case, docs/method.md 4.2): the launcher runs
  // scripts/analyze_flexible.py at the end, which adds the case's figures to summary.json.
  if (c.hold().enabled() && solver == "rod" && n == 1) std::cout << "analysis=flexible\n";
  return 0;
}

// The merged case (every --set applied) into the run folder, so that the folder reproduces itself:
// `deploy/launch.sh DIR/case.textproto` runs the same case, with the same digest.
void write_case(const thinfsi::CoupledCase& c, const Args& args, const std::string& path) {
  std::ostringstream file;
  file << "# The case as run: " << args.case_path;
  for (const auto& o : args.overrides)
    file << " --set " << o;
  file << "\n# digest " << thinfsi::common::case_digest(c)
       << " (docs/protocol.md, \"The case digest\")\n"
       << thinfsi::common::to_text(c);
  try {  // never through a link put at that name
    thinfsi::common::replace_file(path, file.str());
  } catch (const thinfsi::common::FileWriteError& e) {
    throw std::runtime_error(std::string("cannot write the case as run: ") + e.what());
  }
}

// After an error: says it, lets the services go (they exit; a service that is gone or hung is
// not waited for beyond the call deadline) and returns `status`.
int stop_services(const std::vector<coupling::Peer*>& peers, const std::string& what, int status) {
  std::cerr << "coordinator: " << what << "\n";
  for (coupling::Peer* peer : peers) {
    try {
      peer->abandon_outstanding();
      peer->shutdown("the coordinator stops: " + what);
    } catch (...) {
    }
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  thinfsi::CoupledCase c;
  try {
    thinfsi::common::load_text_proto(args.case_path, c);
    for (const auto& o : args.overrides)
      thinfsi::common::apply_override(c, o);
    coord::check_coupled_case(c, args.case_path, std::nullopt, !args.fluid_elsewhere);
  } catch (const std::exception& e) {
    std::cerr << "coordinator: " << e.what() << "\n";
    return 2;
  }
  const std::string name = c.name().empty() ? "coupled" : c.name();
  const std::string out =
      !args.out.empty()
          ? args.out
          : (c.output().directory().empty() ? "runs/" + name : c.output().directory());
  if (const std::string p = coord::output_folder_problem(out); !p.empty()) {
    std::cerr << "coordinator: " << p << "\n";
    return 2;
  }
  if (args.describe) return describe(c, out);
  const int structure_count = thinfsi::rod_app::structure_count(c, args.case_path);
  if (!args.prepare_out && int(args.structures.size()) != structure_count) {
    std::cerr << "coordinator: " << args.structures.size()
              << " --structure endpoints given, but the case lists " << structure_count
              << " structures; give one --structure per structure, in the case's order\n";
    return 2;
  }
  try {
    const auto use = args.resume      ? coord::FolderUse::resume
                     : args.overwrite ? coord::FolderUse::overwrite
                                      : coord::FolderUse::fresh;
    const std::vector<std::string> removed = coord::prepare_output_dir(out, use);
    if (!removed.empty() && !args.quiet)
      std::cout << "coordinator: removed " << removed.size() << " files of the previous run from "
                << out << std::endl;
  } catch (const std::invalid_argument& e) {
    std::cerr << "coordinator: " << e.what() << "\n";
    return 2;
  }
  if (args.prepare_out) return 0;
  const std::string digest = thinfsi::common::case_digest(c);
  try {
    write_case(c, args, out + "/case.textproto");
  } catch (const std::exception& e) {
    std::cerr << "coordinator: " << e.what() << " (check that --out names a writable folder)\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The parent's death (kill -9 of the launcher) arrives as SIGTERM: a clean stop.
  if (args.parent_pid > 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != pid_t(args.parent_pid)) g_stop = true;  // it died before the prctl
  }

  const auto wall0 = std::chrono::steady_clock::now();
  zmq::context_t context;
  coupling::PeerOptions peer_options;
  peer_options.case_digest = digest;  // a service that parsed another case refuses it
  peer_options.run_folder = out;      // the services confine their files to it
  const thinfsi::common::SocketSecurity security =
      thinfsi::common::socket_security(c, args.curve_keys, 0);
  const std::string& keys = security.curve_keys;
  std::unique_ptr<coupling::Recorder> recorder;  // outlives the peers
  if (args.record) {
    try {
      recorder = std::make_unique<coupling::Recorder>(out + "/messages.rec");
    } catch (const std::exception& e) {
      std::cerr << "coordinator: --record: " << e.what() << "\n";
      return 2;
    }
    peer_options.recorder = recorder.get();
  }
  // Each service has its own key pair: the coordinator checks each one's public key.
  std::optional<coupling::CurveClientKeys> fluid_keys;
  std::vector<std::optional<coupling::CurveClientKeys>> structure_keys(
      static_cast<std::size_t>(structure_count));
  try {
    if (!keys.empty()) {
      fluid_keys = coupling::coordinator_keys(keys, coupling::fluid_key_name());
      for (int k = 0; k < structure_count; ++k)
        structure_keys[std::size_t(k)] =
            coupling::coordinator_keys(keys, coupling::structure_key_name(k));
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "coordinator: " << e.what() << "\n";
    return 2;
  }
  peer_options.connection.max_message_bytes = security.max_message_bytes;
  coupling::PeerOptions fluid_options = peer_options;
  fluid_options.connection.curve = fluid_keys;
  coupling::FluidPeer fluid(context, args.fluid, fluid_options);
  // One peer per structure; with several, each is named in every message by its place and name.
  std::vector<std::unique_ptr<coupling::StructurePeer>> structure_peers;
  std::vector<coupling::StructurePeer*> structures;
  std::vector<coupling::Peer*> peers{&fluid};
  std::vector<std::string> names;
  for (int k = 0; k < structure_count; ++k) {
    coupling::PeerOptions o = peer_options;
    o.connection.curve = structure_keys[std::size_t(k)];
    o.structure_index = k;  // in every record of a recording
    if (c.structures_size() > 0) {
      names.push_back(thinfsi::rod_app::structure_name(c.structures(k), k));
      o.label = "structure " + std::to_string(k) + ", '" + names.back() + "'";
    }
    structure_peers.push_back(
        std::make_unique<coupling::StructurePeer>(context, args.structures[std::size_t(k)], o));
    structures.push_back(structure_peers.back().get());
    peers.push_back(structures.back());
  }
  coupling::StructurePeer& structure = *structures[0];
  try {
    // The case's coupling scheme: the paper's explicit staggered one, or the implicit one (one
    // structure; the case check refuses it with several).
    const std::optional<coord::ImplicitOptions> implicit = coord::implicit_options(c);
    std::unique_ptr<coord::CouplingScheme> scheme;
    if (implicit) {
      scheme = std::make_unique<coord::ImplicitScheme>(fluid, structure, *implicit);
    } else {
      auto explicit_scheme = std::make_unique<coord::ExplicitStaggered>(fluid, structures);
      explicit_scheme->use_protocol_extensions(!args.basic_protocol);
      scheme = std::move(explicit_scheme);
    }
    coord::CouplingScheme& coupled = *scheme;
    coupled.start();
    if (!args.quiet)
      for (std::size_t k = 0; k < structures.size(); ++k)
        std::cout << (k == 0 ? "coordinator: " + fluid.name() + " and " : "             ")
                  << structures[k]->name() << (k + 1 == structures.size() ? " ready" : ",")
                  << std::endl;
    // A plate in a stream (inflow on the left, a rigid structure): its exact reference exists
    // only with an attached shock. Said now; the run goes on and its summary says it again.
    const bool plate_case = c.boundaries().left().kind() == thinfsi::BoundarySpec::INFLOW &&
                            c.structures_size() == 0 && c.structure().solver() == "rigid";
    const double plate_gamma = c.gas().gamma() == 0 ? 1.4 : c.gas().gamma();
    if (plate_case) {
      const auto& inf = c.boundaries().left().state();
      const double mach = inf.u() / std::sqrt(plate_gamma * inf.p() / inf.rho());
      const auto ref = coord::plate_reference_of(coupled.interface(), mach, plate_gamma);
      if (!ref.attached)
        std::cerr << "coordinator: the plate has no attached-shock reference: " << ref.reason
                  << "; the run goes on, and summary.json's \"plate\" gives no exact values\n";
    }
    coord::RunOptions o;
    o.t_end = c.end_time();
    o.max_steps = args.max_steps >= 0 ? args.max_steps : c.max_steps();
    o.output_interval = c.output().interval();
    o.output_prefix = out + "/out";
    o.history_path = out + "/history.csv";
    o.progress_every = args.quiet ? std::numeric_limits<std::int64_t>::max() : 250;
    o.hold = {c.hold().enabled(), c.hold().max_time(), c.hold().max_steps(), c.hold().tolerance()};
    o.stop = &g_stop;
    o.checkpoint_dir = out;
    o.checkpoint_interval = c.output().checkpoint_interval();
    o.resume = args.resume;
    o.structure_names = names;
    o.coupling_columns = implicit.has_value();
    o.keep_alive_seconds = args.keep_alive;
    if (recorder)  // the file holds every whole step, whatever ends the run
      o.after_step = [r = recorder.get()] {
        try {
          r->flush();
        } catch (const std::runtime_error& e) {
          throw coord::WriteError(std::string("--record: ") + e.what());
        }
      };
    std::ostringstream silent;
    const coord::RunSummary s = coord::run(coupled, o, args.quiet ? silent : std::cout);
    coord::write_history_h5(o.history_path, out + "/history.h5");

    // The case's own figures: the load on the structure from the flow at the end.
    const coupling::InterfaceState& rod = coupled.interface();
    fluid.set_interface(rod.geometry);  // the protocol's order: the interface, then pressures
    const coupling::Pressures p = fluid.pressures(coord::pressure_query(rod));
    const coord::Load load = coord::integrate_load(rod.quadrature, p);
    // Several structures: each one's load and deflection at the end.
    thinfsi::common::Json each = thinfsi::common::Json::array();
    for (std::size_t k = 0; k < structures.size() && structures.size() > 1; ++k) {
      const coupling::InterfaceState& rk = coupled.interface_at(k);
      coord::Load lk = load;
      if (k > 0) {
        fluid.set_interface(rk.geometry);
        lk = coord::integrate_load(rk.quadrature, fluid.pressures(coord::pressure_query(rk)));
      }
      const std::array<double, 2> m = coord::middle_point(rk.geometry), m0 = coupled.middle0_at(k);
      each.push_back({{"name", names[k]},
                      {"solver", structures[k]->info().name},
                      {"force", {{"fx", lk.fx}, {"fy", lk.fy}}},
                      {"deflection", {{"x", m[0] - m0[0]}, {"y", m[1] - m0[1]}}},
                      {"service_seconds", structures[k]->stats().service_seconds}});
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    thinfsi::common::Json js;
    js["case"] = name;
    js["case_file"] = args.case_path;
    js["case_digest"] = digest;  // of the merged case, case.textproto in this folder
    js["fluid"] = fluid.info().name;
    js["structure"] = structure.info().name;
    js["ended_by"] = s.stopped
                         ? "interrupted"
                         : (o.max_steps > 0 && s.steps >= o.max_steps ? "max_steps" : "end_time");
    js["held_steps"] = s.held_steps;
    js["steps"] = s.steps;
    js["time"] = s.time;
    js["wall_seconds"] = wall;
    js["messaging_fraction"] = s.messaging_fraction();
    js["step_seconds"] = s.step_seconds;
    js["outputs"] = s.outputs;
    js["output_seconds"] = s.output_seconds;
    js["history_seconds"] = s.history_seconds;
    js["fluid_service_seconds"] = fluid.stats().service_seconds;
    js["structure_service_seconds"] = structure.stats().service_seconds;
    js["force"] = {{"fx", load.fx}, {"fy", load.fy}};
    if (structures.size() > 1) js["structures"] = each;
    js["scheme"] = implicit ? "implicit" : "explicit";
    if (implicit) {
      js["acceleration"] = implicit->acceleration;
      js["mean_coupling_iterations"] =
          s.steps_taken > 0 ? double(s.coupling_iterations) / double(s.steps_taken) : 0.0;
      js["max_coupling_iterations"] = s.max_coupling_iterations;
      js["unconverged_steps"] =
          static_cast<const coord::ImplicitScheme&>(coupled).unconverged_steps();
    }
    // The probes the fluid service recorded beside the results (probes.csv): their figures.
    if (c.probes_size() > 0 || c.rod_probes_size() > 0) {
      const std::string csv = out + "/probes.csv";
      std::vector<coord::ProbePoint> points;
      for (const auto& q : c.probes())
        points.push_back({q.name(), q.point().x(), q.point().y()});
      try {
        if (!std::filesystem::exists(csv))
          throw std::runtime_error("no " + csv +
                                   " (the fluid service writes it in its run folder)");
        js["probes"] = coord::probe_summary(csv, points);
      } catch (const std::runtime_error& e) {
        std::cerr << "coordinator: " << e.what() << "; summary.json gives no \"probes\"\n";
      }
    }
    if (plate_case) {
      const auto& inf = c.boundaries().left().state();
      const coord::PlateFigures f =
          coord::plate_figures(rod, p, inf.rho(), inf.u(), inf.p(), plate_gamma);
      js["plate"] = coord::plate_figures_json(f);
      if (!args.quiet)
        std::printf(
            "plate at %.2f deg, Mach %.3g: lift %.5f (exact %.5f, error %+.2f %%); "
            "windward p/p_inf %.4f (exact %.4f); leeward %.4f (exact %.4f)\n",
            f.alpha_deg, f.mach, f.lift, f.lift_exact, f.lift_error_percent, f.p_windward,
            f.p_windward_exact, f.p_leeward, f.p_leeward_exact);
    }
    thinfsi::common::write_json_file(out + "/summary.json", js);
    fluid.shutdown("run complete");
    for (coupling::StructurePeer* peer : structures)
      peer->shutdown("run complete");
    if (!args.quiet)
      std::cout << "coordinator: " << s.held_steps << " held + " << s.steps
                << " coupled steps to t = " << s.time << " in " << wall << " s (messaging "
                << 100 * s.messaging_fraction() << " % of the step time); results in " << out
                << std::endl;
    return s.stopped ? 130 : 0;
  } catch (const coord::SchemeRefused& e) {  // the case's scheme asks what a service lacks
    return stop_services(peers, e.what(), 2);
  } catch (const coupling::CouplingError& e) {
    // A service that parsed another case is bad input (exit 2), like a damaged checkpoint.
    const bool bad_input = e.code() == coupling::ErrorCode::case_mismatch;
    return stop_services(peers, e.what(), bad_input ? 2 : 3);
  } catch (const coord::WriteError& e) {
    return stop_services(peers, e.what(), 4);
  } catch (const thinfsi::common::JsonFileError& e) {  // summary.json
    return stop_services(peers, e.what(), 4);
  } catch (const coord::CheckpointError& e) {
    return stop_services(peers, e.what(), 2);
  } catch (const std::invalid_argument& e) {
    return stop_services(peers, e.what(), 2);
  } catch (const std::exception& e) {
    return stop_services(peers, e.what(), 3);
  }
}
