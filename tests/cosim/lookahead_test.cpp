// The lookahead of the coupled step (ExplicitStaggered::step, docs/protocol.md section 5): the next
// step's SET_INTERFACE and REQUEST_PRESSURE go to the fluid during the step before, only when that
// step follows directly; a stop, a failure or the end of the held phase leave the peers in step.
#include <gtest/gtest.h>
#include <pthread.h>

#include <csignal>

#include <atomic>
#include <chrono>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>

#include "coordinator/explicit_staggered.hpp"
#include "coordinator/run.hpp"
#include "fakes.hpp"

namespace thinfsi::coupling {
namespace {

using testing::FakeFluid;
using testing::FakeStructure;
using testing::quick;
using testing::ServedModel;
using testing::StopOnLine;

// Fake services and the coordinator's peers and run on them, one set per coordinator under test.
// `extensions`: whether the run uses the protocol extensions (the pipelined step: the next
// ADVANCE goes ahead too) or the basic messages.
struct Services {
  Services(zmq::context_t& context, const std::string& name, bool extensions)
      : fluid_service(context, fluid_model, "inproc://fluid-" + name),
        structure_service(context, structure_model, "inproc://structure-" + name),
        fluid(context, fluid_service.endpoint(), quick()),
        structure(context, structure_service.endpoint(), quick()),
        run(fluid, structure) {
    run.use_protocol_extensions(extensions);
    run.start();
  }
  FakeFluid fluid_model;
  FakeStructure structure_model;
  ServedModel fluid_service, structure_service;
  FluidPeer fluid;
  StructurePeer structure;
  coordinator::ExplicitStaggered run;
};

class Lookahead : public ::testing::TestWithParam<bool> {
 protected:
  bool extensions() const { return GetParam(); }
  // The requests of the next step out after a step: SET_INTERFACE (with the pressures) and the
  // ADVANCE, or SET_INTERFACE and REQUEST_PRESSURE.
  std::size_t ahead() const { return 2; }
};

const coordinator::NextStepFollows kAlways = [](double) {
  return std::optional<coordinator::NextStep>(coordinator::NextStep{1.0});
};

TEST_P(Lookahead, TheNextStepsBoundaryConditionsAreOutWhenAStepReturns) {
  zmq::context_t context;
  Services a(context, "a", extensions()), b(context, "b", extensions());
  for (int n = 0; n < 3; ++n) {
    const coordinator::StepRecord ra = a.run.step(1.0, kAlways);
    const coordinator::StepRecord rb = b.run.step(1.0);
    EXPECT_TRUE(a.run.posted_ahead());
    EXPECT_FALSE(b.run.posted_ahead());
    EXPECT_EQ(a.fluid.connection().outstanding(), ahead());
    EXPECT_EQ(a.run.advance_ahead(), extensions());
    EXPECT_EQ(b.fluid.connection().outstanding(), 0u);
    // The same algorithm either way: the same steps, loads and rod.
    EXPECT_EQ(ra.dt, rb.dt);
    EXPECT_EQ(ra.time, rb.time);
    EXPECT_EQ(ra.fx, rb.fx);
    EXPECT_EQ(ra.fy, rb.fy);
    EXPECT_EQ(a.run.interface().geometry.points, b.run.interface().geometry.points);
    EXPECT_EQ(a.structure_model.last_pressures.p_minus, b.structure_model.last_pressures.p_minus);
  }
  a.run.step(1.0);  // takes the step sent ahead, sends nothing further
  EXPECT_FALSE(a.run.posted_ahead());
  EXPECT_EQ(a.fluid.connection().outstanding(), 0u);
  EXPECT_EQ(a.fluid_model.advances, 4);
  EXPECT_EQ(a.structure_model.advances, 4);
}

TEST_P(Lookahead, AStepSentAheadMustBeTakenBeforeACheckpoint) {
  zmq::context_t context;
  Services s(context, "c", extensions());
  s.run.step(1.0, kAlways);
  EXPECT_THROW(s.run.checkpoint("/nonexistent/x"), std::logic_error);
  EXPECT_THROW(s.run.held_step(1.0, 0.0), std::logic_error);
  s.run.step(1.0);
  EXPECT_EQ(s.fluid.connection().outstanding(), 0u);
}

TEST_P(Lookahead, AFailureOfTheRequestsSentAheadIsReportedByTheirStepAndLeavesThePeersInStep) {
  zmq::context_t context;
  Services s(context, "d", extensions());
  s.fluid_model.fail_pressure_call = 3;  // step 3's, sent ahead by step 2
  s.run.step(1.0, kAlways);
  s.run.step(1.0, kAlways);
  EXPECT_TRUE(s.run.posted_ahead());
  try {
    s.run.step(1.0, kAlways);
    ADD_FAILURE() << "the pressures sent ahead must fail their step";
  } catch (const CouplingError& e) {
    EXPECT_EQ(e.code(), ErrorCode::model_failure);
    const std::string refused =
        extensions() ? "refused SET_INTERFACE: its pressure request" : "refused REQUEST_PRESSURE";
    EXPECT_NE(std::string(e.what()).find(refused), std::string::npos) << e.what();
  }
  EXPECT_FALSE(s.run.posted_ahead());
  EXPECT_EQ(s.fluid.connection().outstanding(), 0u);
  EXPECT_EQ(s.run.step(1.0, kAlways).step, 3);  // the next step runs normally
  EXPECT_EQ(s.structure_model.advances, 3);
  s.run.step(1.0);
}

TEST_P(Lookahead, AStopWhileAStepIsSentAheadTakesThatStepAndEndsInStep) {
  zmq::context_t context;
  Services s(context, "e", extensions());
  s.structure_model.vy = 0.1;  // dt = dt_CFL = 0.04
  std::atomic<bool> stop{false};
  StopOnLine stopper(stop, "coupled step 3 ");
  std::ostream progress(&stopper);
  coordinator::RunOptions o;
  o.t_end = 10.0;
  o.progress_every = 1;
  o.stop = &stop;
  const coordinator::RunSummary summary = coordinator::run(s.run, o, progress);
  EXPECT_TRUE(summary.stopped);
  // Step 3 had sent step 4 ahead when the flag came up: step 4 is taken, then the run stops.
  EXPECT_EQ(summary.steps, 4);
  EXPECT_EQ(s.fluid_model.advances, 4);
  EXPECT_FALSE(s.run.posted_ahead());
  EXPECT_EQ(s.fluid.connection().outstanding(), 0u);
  EXPECT_EQ(s.fluid.stable_dt(), 0.04);  // the peers are in step
}

TEST_P(Lookahead, AStopInTheHeldPhaseSettlesTheHeldInterfaceSentAhead) {
  zmq::context_t context;
  Services s(context, "f", extensions());
  std::atomic<bool> stop{false};
  StopOnLine stopper(stop, "held step 3 ");
  std::ostream progress(&stopper);
  coordinator::RunOptions o;
  o.t_end = 1.0;
  o.hold = {true, 10.0, 100, 0.0};
  o.progress_every = 1;
  o.stop = &stop;
  const coordinator::RunSummary summary = coordinator::run(s.run, o, progress);
  EXPECT_TRUE(summary.stopped);
  // The fourth held SET_INTERFACE had gone ahead; its reply was taken, nothing is left. With the
  // extensions its ADVANCE had gone too: that step is taken, then the run stops.
  const int held = extensions() ? 4 : 3;
  EXPECT_EQ(summary.held_steps, held);
  EXPECT_EQ(s.fluid_model.advances, held);
  EXPECT_EQ(s.fluid_model.resting_interfaces, 4);
  EXPECT_EQ(s.fluid.connection().outstanding(), 0u);
  EXPECT_EQ(s.fluid.stable_dt(), 0.04);
}

TEST_P(Lookahead, AHoldEndingByItsToleranceLeavesNoStepSentAhead) {
  // The residual falls 100-fold a step, from above twice the tolerance to below it: the held step
  // sent ahead (with the extensions) is skipped by the fluid and settled by the run.
  zmq::context_t context;
  Services s(context, "j", extensions());
  s.fluid_model.residual_drop = 100.0;
  coordinator::RunOptions o;
  o.t_end = 0.025;
  o.hold = {true, 10.0, 100, 1e-5};  // residuals 1e-2, 1e-4, 1e-6: steady after 3 steps
  std::ostringstream progress;
  const coordinator::RunSummary summary = coordinator::run(s.run, o, progress);
  EXPECT_EQ(summary.held_steps, 3);
  EXPECT_EQ(summary.steps, 1);
  EXPECT_EQ(s.fluid_model.advances, 4);  // 3 held + 1 coupled: the one sent ahead was skipped
  EXPECT_DOUBLE_EQ(s.fluid_model.time, 3 * 0.04 + 0.025);  // the coupled step: dt_b
  EXPECT_EQ(s.fluid.connection().outstanding(), 0u);
}

TEST_P(Lookahead, ARunGivesTheSameStepsWithAndWithoutIt) {
  zmq::context_t context;
  Services a(context, "g", extensions()), b(context, "h", extensions());
  for (Services* s : {&a, &b})
    s->structure_model.vy = 0.1;
  coordinator::RunOptions o;
  o.t_end = 0.5;
  o.output_interval = 0.13;
  o.output_prefix = "unused";
  o.hold = {true, 10.0, 5, 0.0};
  std::ostringstream progress;
  const coordinator::RunSummary sa = coordinator::run(a.run, o, progress);
  o.lookahead = false;
  const coordinator::RunSummary sb = coordinator::run(b.run, o, progress);
  EXPECT_EQ(sa.held_steps, sb.held_steps);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_EQ(a.run.time(), b.run.time());
  EXPECT_EQ(a.run.interface().geometry.points, b.run.interface().geometry.points);
  EXPECT_EQ(a.fluid_model.advances, b.fluid_model.advances);
  EXPECT_EQ(a.fluid_model.time, b.fluid_model.time);
  EXPECT_EQ(a.fluid.connection().outstanding(), 0u);
}

TEST_P(Lookahead, ASignalDuringAStepDoesNotBreakIt) {
  // Ctrl-C reaches the coordinator while it waits for replies: the wait goes on and the run loop
  // stops with a checkpoint between steps (a handler without SA_RESTART, like the coordinator's).
  struct sigaction action {};
  action.sa_handler = [](int) {};
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  sigaction(SIGUSR1, &action, &previous);
  zmq::context_t context;
  Services s(context, "i", extensions());
  s.structure_model.hang = true;  // the structure's advance waits for `release`
  const pthread_t waiting = pthread_self();
  std::thread signaller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    pthread_kill(waiting, SIGUSR1);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    s.structure_model.release = true;
  });
  EXPECT_NO_THROW(s.run.step(1.0));
  signaller.join();
  sigaction(SIGUSR1, &previous, nullptr);
  EXPECT_EQ(s.structure_model.advances, 1);
}

INSTANTIATE_TEST_SUITE_P(, Lookahead, ::testing::Bool(),
                         [](const auto& p) { return p.param ? "pipelined" : "basic"; });

}  // namespace
}  // namespace thinfsi::coupling
