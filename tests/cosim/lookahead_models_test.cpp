// The lookahead with the real models: the flexible rod case on a coarse grid, the fluid and rod
// models served on threads over inproc:// and driven by the real run loop, with outputs and
// checkpoints on the way. With the lookahead (ExplicitStaggered::step) the run must be bitwise the
// run without it, and a run stopped while a step was sent ahead must resume to the same bits.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "case_setup.hpp"
#include "common/case_file.hpp"
#include "common/h5.hpp"
#include "coordinator/explicit_staggered.hpp"
#include "coordinator/run.hpp"
#include "coupled_case.pb.h"
#include "fakes.hpp"
#include "fluid_model.hpp"
#include "rod_model.hpp"

namespace thinfsi::coupling {
namespace {

namespace fs = std::filesystem;
using testing::ServedModel;
using testing::StopOnLine;

// cases/flexible_short.textproto (130 x 240), 12 held steps, about 40 coupled steps with an
// output every 0.1 ms and a checkpoint every 0.25 ms.
thinfsi::CoupledCase the_case() {
  thinfsi::CoupledCase c;
  thinfsi::common::load_text_proto(std::string(THINFSI_ROOT) + "/cases/flexible_short.textproto",
                                   c);
  for (const char* o : {"hold.max_steps=12", "hold.max_time=0", "end_time=0.0006",
                        "output.interval=0.0001", "output.checkpoint_interval=0.00025"})
    thinfsi::common::apply_override(c, o);
  return c;
}

// One coordinator with its two services, as deploy/launch.sh and coordinator_main.cpp set them up.
struct CoupledServices {
  CoupledServices(zmq::context_t& context, const thinfsi::CoupledCase& c, const std::string& name,
                  bool extensions = true)
      : fluid_model(setup(c)),
        rod_model(thinfsi::structure_service::rod_params_of(c, "flexible_short (structure)")),
        fluid_service(context, fluid_model, "inproc://fluid-" + name),
        structure_service(context, rod_model, "inproc://structure-" + name),
        fluid(context, fluid_service.endpoint()),
        structure(context, structure_service.endpoint()),
        run(fluid, structure) {
    run.use_protocol_extensions(extensions);
    run.start();
  }
  static thinfsi::fluid_app::FluidSetup setup(const thinfsi::CoupledCase& c) {
    thinfsi::fluid_app::FluidSetup s = thinfsi::fluid_app::fluid_setup_from(c, "flexible_short");
    s.options.threads = 1;
    return s;
  }
  thinfsi::fluid_service::CoupledFluid fluid_model;
  thinfsi::structure_service::CoupledRod rod_model;
  ServedModel fluid_service, structure_service;
  FluidPeer fluid;
  StructurePeer structure;
  coordinator::ExplicitStaggered run;
};

coordinator::RunOptions options(const thinfsi::CoupledCase& c, const fs::path& dir) {
  coordinator::RunOptions o;
  o.t_end = c.end_time();
  o.output_interval = c.output().interval();
  o.output_prefix = (dir / "out").string();
  o.history_path = (dir / "history.csv").string();
  o.hold = {c.hold().enabled(), c.hold().max_time(), c.hold().max_steps(), c.hold().tolerance()};
  o.checkpoint_dir = dir.string();
  o.checkpoint_interval = c.output().checkpoint_interval();
  return o;
}

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_lookahead_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The history without its two timing columns (step_seconds, messaging_seconds: 14th and 15th).
std::vector<std::string> history(const fs::path& dir) {
  std::ifstream in(dir / "history.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    std::stringstream cells(line);
    std::string cell, kept;
    for (int k = 0; std::getline(cells, cell, ','); ++k)
      if (k != 13 && k != 14) kept += cell + ',';
    lines.push_back(kept);
  }
  return lines;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same_state(CoupledServices& a, CoupledServices& b) {
  for (int k = 0; k < 4; ++k)
    EXPECT_TRUE(same_bits(a.fluid_model.solver().state().c[std::size_t(k)],
                          b.fluid_model.solver().state().c[std::size_t(k)]))
        << "conserved variable " << k;
  const auto xa = a.rod_model.rod().positions(), xb = b.rod_model.rod().positions();
  EXPECT_TRUE(same_bits({xa.begin(), xa.end()}, {xb.begin(), xb.end()})) << "rod positions";
  EXPECT_EQ(a.run.time(), b.run.time());
}

void expect_same_outputs(const fs::path& a, const fs::path& b, int outputs) {
  for (int k = 0; k < outputs; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "fields_%06d.h5", k);
    ASSERT_TRUE(fs::exists(a / name)) << name;
    const thinfsi::common::H5Reader ra((a / name).string()), rb((b / name).string());
    for (const char* f :
         {"fields/rho", "fields/u", "fields/v", "fields/p", "fields/phi", "rod/points"})
      EXPECT_TRUE(same_bits(ra.read(f), rb.read(f))) << name << " " << f;
  }
}

TEST(LookaheadModels, TheFlexibleCaseIsBitwiseTheSameWithAndWithoutIt) {
  const thinfsi::CoupledCase c = the_case();
  const fs::path da = scratch("with"), db = scratch("without");
  zmq::context_t context;
  CoupledServices a(context, c, "with"), b(context, c, "without");
  std::ostringstream progress;
  const coordinator::RunSummary sa = coordinator::run(a.run, options(c, da), progress);
  coordinator::RunOptions ob = options(c, db);
  ob.lookahead = false;
  const coordinator::RunSummary sb = coordinator::run(b.run, ob, progress);
  EXPECT_EQ(sa.held_steps, 12);
  EXPECT_GT(sa.steps, 20);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_EQ(sa.outputs, sb.outputs);
  EXPECT_GE(sa.outputs, 6);
  EXPECT_EQ(history(da), history(db));
  expect_same_state(a, b);
  expect_same_outputs(da, db, sa.outputs);
  EXPECT_EQ(a.fluid.connection().outstanding(), 0u);  // the run leaves nothing out
}

TEST(LookaheadModels, TheProtocolExtensionsChangeNoBit) {
  // The pipelined step (SET_INTERFACE with the pressures, the bounded ADVANCE sent ahead, the
  // structure's ADVANCE with its load) against the basic messages, both with the lookahead.
  const thinfsi::CoupledCase c = the_case();
  const fs::path da = scratch("extended"), db = scratch("basic");
  zmq::context_t context;
  CoupledServices a(context, c, "extended"), b(context, c, "basic", false);
  std::ostringstream progress;
  const coordinator::RunSummary sa = coordinator::run(a.run, options(c, da), progress);
  const coordinator::RunSummary sb = coordinator::run(b.run, options(c, db), progress);
  EXPECT_EQ(sa.held_steps, sb.held_steps);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_EQ(history(da), history(db));
  expect_same_state(a, b);
  expect_same_outputs(da, db, sa.outputs);
}

TEST(LookaheadModels, ARunStoppedWhileAStepWasSentAheadResumesToTheSameBits) {
  const thinfsi::CoupledCase c = the_case();
  const fs::path straight = scratch("straight"), stopped = scratch("stopped");
  zmq::context_t context;
  CoupledServices a(context, c, "straight");
  std::ostringstream progress;
  const coordinator::RunSummary sa = coordinator::run(a.run, options(c, straight), progress);
  {
    CoupledServices b(context, c, "stopped");
    std::atomic<bool> stop{false};
    StopOnLine stopper(stop, "coupled step 10 ");  // steps 9 and 10 follow directly
    std::ostream stop_progress(&stopper);
    coordinator::RunOptions o = options(c, stopped);
    o.progress_every = 1;
    o.stop = &stop;
    const coordinator::RunSummary sb = coordinator::run(b.run, o, stop_progress);
    EXPECT_TRUE(sb.stopped);
    EXPECT_EQ(sb.steps, 11);  // step 10 had sent step 11 ahead
  }
  CoupledServices resumed(context, c, "resumed");
  coordinator::RunOptions o = options(c, stopped);
  o.resume = true;
  const coordinator::RunSummary sr = coordinator::run(resumed.run, o, progress);
  EXPECT_EQ(sr.steps, sa.steps);
  EXPECT_EQ(history(straight), history(stopped));
  expect_same_state(a, resumed);
  expect_same_outputs(straight, stopped, sa.outputs);
}

}  // namespace
}  // namespace thinfsi::coupling
