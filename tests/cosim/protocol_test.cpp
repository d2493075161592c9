// The whole protocol in one process: fake fluid and structure served on threads over inproc://,
// driven by the real peers and the real coupled step.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "coordinator/explicit_staggered.hpp"
#include "coordinator/run.hpp"
#include "coupling/codec.hpp"
#include "fakes.hpp"

namespace thinfsi::coupling {
namespace {

using testing::FakeFluid;
using testing::FakeStructure;
using testing::quick;
using testing::Rendezvous;
using testing::ServedModel;

// A peer that can send any message, to play a wrong or confused coordinator.
class RawPeer : public Peer {
 public:
  using Peer::call;
  using Peer::Peer;
};

class Protocol : public ::testing::Test {
 protected:
  zmq::context_t context;
  FakeFluid fluid_model;
  FakeStructure structure_model;
  ServedModel fluid_service{context, fluid_model, "inproc://fluid"};
  ServedModel structure_service{context, structure_model, "inproc://structure"};
};

TEST_F(Protocol, HandshakeReportsWhatEachSolverOffers) {
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  EXPECT_EQ(fluid.hello().name, "fake-fluid");
  EXPECT_EQ(fluid.grid().dx, 0.1);
  EXPECT_EQ(fluid.grid().dy, 0.05);
  EXPECT_EQ(structure.hello().structure->nodes, 3);
  EXPECT_EQ(structure.name(), "structure service 'fake-structure' at inproc://structure");
}

TEST_F(Protocol, VersionMismatchIsRefusedNamingBothSides) {
  PeerOptions o = quick();
  o.protocol_version = kProtocolVersion + 1;
  o.client_name = "future-coordinator";
  FluidPeer fluid(context, "inproc://fluid", o);
  try {
    fluid.hello();
    FAIL() << "a version mismatch must be refused";
  } catch (const VersionMismatch& e) {
    EXPECT_EQ(e.code(), ErrorCode::version_mismatch);
    EXPECT_EQ(e.info().expected_version, kProtocolVersion);
    EXPECT_EQ(e.info().received_version, kProtocolVersion + 1);
    const std::string what = e.what();
    EXPECT_NE(what.find("'future-coordinator' speaks protocol version 2"), std::string::npos)
        << what;
    EXPECT_NE(what.find("fluid 'fake-fluid' speaks version 1"), std::string::npos) << what;
  }
}

TEST_F(Protocol, RoleMismatchIsRefused) {
  FluidPeer wrong(context, "inproc://structure", quick());  // a fluid peer on the structure
  try {
    wrong.hello();
    FAIL();
  } catch (const VersionMismatch& e) {
    EXPECT_EQ(e.code(), ErrorCode::role_mismatch);
    EXPECT_NE(std::string(e.what()).find("expects a fluid service but structure 'fake-structure'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(Protocol, WrongKindIsAProtocolViolationNamingExpectedAndReceived) {
  RawPeer raw(context, "inproc://fluid", Role::fluid, quick());
  try {  // before HELLO
    raw.call(QueryStableDt{}, Kind::stable_dt_reply, std::chrono::milliseconds(1000));
    FAIL();
  } catch (const ProtocolViolation& e) {
    EXPECT_EQ(e.info().expected, Kind::hello);
    EXPECT_EQ(e.info().received, Kind::query_stable_dt);
    EXPECT_NE(std::string(e.what()).find("expected HELLO, received QUERY_STABLE_DT"),
              std::string::npos)
        << e.what();
  }
  raw.hello();
  try {  // ADVANCE before SET_INTERFACE
    raw.call(Advance{0.01, 0.0, 0}, Kind::advanced, std::chrono::milliseconds(1000));
    FAIL();
  } catch (const ProtocolViolation& e) {
    EXPECT_EQ(e.info().expected, Kind::set_interface);
    EXPECT_EQ(e.info().received, Kind::advance);
    EXPECT_NE(e.info().origin.find("fake-fluid"), std::string::npos);
  }
  try {  // a structure's message sent to the fluid
    raw.call(SetPressures{}, Kind::ack, std::chrono::milliseconds(1000));
    FAIL();
  } catch (const ProtocolViolation& e) {
    EXPECT_EQ(e.info().received, Kind::set_pressures);
    EXPECT_NE(std::string(e.what()).find("cannot take SET_PRESSURES"), std::string::npos);
  }
  // The service is still serving.
  EXPECT_EQ(
      raw.call(QueryStableDt{}, Kind::stable_dt_reply, std::chrono::milliseconds(1000)).kind(),
      Kind::stable_dt_reply);
}

TEST_F(Protocol, MalformedBytesGetAStructuredErrorAndTheServiceGoesOn) {
  Connection c(context, "inproc://fluid", "fluid");
  c.send("\xff\xff\xff garbage");
  const Message reply = decode(c.receive(std::chrono::milliseconds(1000)));
  ASSERT_EQ(reply.kind(), Kind::error);
  EXPECT_EQ(std::get<Error>(reply.body).info.code, ErrorCode::malformed);
  EXPECT_EQ(std::get<Error>(reply.body).info.origin, "fluid 'fake-fluid'");
  FluidPeer fluid(context, "inproc://fluid", quick());
  EXPECT_EQ(fluid.hello().name, "fake-fluid");
}

TEST_F(Protocol, ModelFailuresAndBadSizesComeBackAsErrors) {
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  fluid.hello();
  structure.hello();
  const InterfaceState rod = structure.interface();
  fluid.set_interface(rod.geometry);
  fluid_model.fail_pressures = true;
  try {
    fluid.pressures(coordinator::pressure_query(rod));
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_EQ(e.code(), ErrorCode::model_failure);
    EXPECT_NE(std::string(e.what()).find("stencil left the grid"), std::string::npos);
  }
  try {
    structure.set_pressures(Pressures{{1.0}, {2.0}});  // 1 value, 2 quadrature points
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
  }
}

TEST_F(Protocol, TheServicesOfferTheExtensionsAndTakeThemAsDocumented) {
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  fluid.hello();
  structure.hello();
  EXPECT_TRUE(fluid.offers(kPipelinedStep));
  EXPECT_TRUE(structure.offers(kAdvanceWithPressures));
  EXPECT_FALSE(structure.offers(kPipelinedStep));
  const InterfaceState rod = structure.interface();
  auto refused = [](auto&& f) {
    try {
      f();
    } catch (const CouplingError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // SET_INTERFACE with the pressures answers with them; a bounded ADVANCE takes min(dt, dt_CFL).
  fluid.post_set_interface(rod.geometry, coordinator::pressure_query(rod));
  EXPECT_EQ(fluid.finish_pressures().p_plus.size(), 2u);
  fluid.post_advance(Advance{.dt = kInfinity, .cfl_bounded = true});
  EXPECT_EQ(fluid.finish_advance().dt, 0.04);  // the fake's dt_CFL
  fluid.set_interface(rod.geometry);
  fluid.post_advance(Advance{.dt = 0.01, .cfl_bounded = true});
  EXPECT_EQ(fluid.finish_advance().dt, 0.01);
  fluid.set_interface(rod.geometry);
  // The residual of the fake's second step is 1/2: a held step below 0.6 is skipped, not taken.
  fluid.post_advance(Advance{.dt = 0.01, .cfl_bounded = true, .skip_below_residual = 0.6});
  const StepInfo skipped = fluid.finish_advance();
  EXPECT_TRUE(skipped.skipped);
  EXPECT_EQ(fluid_model.advances, 2);
  fluid.set_interface(rod.geometry);
  EXPECT_NE(refused([&] { fluid.advance(kInfinity, 0.0, 0); }).find("needs a finite dt > 0"),
            std::string::npos);
  fluid.set_interface(rod.geometry);
  EXPECT_NE(refused([&] {
              fluid.post_advance(Advance{.dt = 0.01, .load = Pressures{{1.0}, {1.0}}});
              fluid.finish_advance();
            }).find("a fluid takes no load"),
            std::string::npos);
  // A structure takes its load with ADVANCE, checked as SET_PRESSURES is; a refused one leaves it
  // as it was.
  EXPECT_NE(refused([&] {
              structure.post_advance(Advance{.dt = 0.01, .load = Pressures{{1.0}, {1.0}}});
              structure.finish_advance();
            }).find("ADVANCE's load carries 1 values per face; the structure has 2"),
            std::string::npos);
  EXPECT_NE(refused([&] {
              structure.post_advance(Advance{.dt = 0.01, .cfl_bounded = true});
              structure.finish_advance();
            }).find("are for fluids"),
            std::string::npos);
  EXPECT_EQ(structure_model.advances, 0);
  structure.post_advance(Advance{.dt = 0.01, .load = Pressures{{1.0, 2.0}, {3.0, 4.0}}});
  const Advanced a = structure.finish_advance();
  EXPECT_EQ(a.step.dt, 0.01);
  EXPECT_EQ(structure_model.advances, 1);
  EXPECT_EQ(structure_model.last_pressures.p_minus, (std::vector<double>{3.0, 4.0}));
}

TEST_F(Protocol, AFailureInsideAPipelinedStepLeavesThePeersInStep) {
  // Basic messages: SET_INTERFACE, REQUEST_PRESSURE (fails), ADVANCE; with the extensions the
  // pressures go with SET_INTERFACE, which then fails, ahead of the ADVANCE. The same peers
  // both times: a service serves the coordinator whose HELLO came first (docs/security.md).
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  for (const bool extensions : {false, true}) {
    SCOPED_TRACE(extensions ? "extensions" : "basic");
    coordinator::ExplicitStaggered coupled(fluid, structure);
    coupled.use_protocol_extensions(extensions);
    coupled.start();
    fluid_model.fail_pressures = true;
    try {
      coupled.step(1.0);
      ADD_FAILURE() << "the step must fail";
    } catch (const CouplingError& e) {
      EXPECT_EQ(e.code(), ErrorCode::model_failure);
      const std::string refused = extensions ? "refused SET_INTERFACE: its pressure request: "
                                             : "refused REQUEST_PRESSURE: ";
      EXPECT_NE(
          std::string(e.what()).find("fluid service 'fake-fluid' at inproc://fluid " + refused),
          std::string::npos)
          << e.what();
    }
    fluid_model.fail_pressures = false;
    const std::int64_t before = structure_model.advances;
    EXPECT_EQ(coupled.step(1.0).step, 1);  // the next step runs normally
    EXPECT_EQ(structure_model.advances, before + 1);
    EXPECT_EQ(fluid.connection().outstanding(), 0u);
  }
}

TEST_F(Protocol, CoupledStepsFollowAlgorithm1) {
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  coordinator::ExplicitStaggered run(fluid, structure);
  run.start();
  // |v_S| = 2, min(dx, dy) = 0.05: dt_b = 0.025 < dt_CFL = 0.04.
  const double dt_b = 0.05 / 2.0;
  for (int n = 1; n <= 3; ++n) {
    const double y_mid = 0.25 + (n - 1) * dt_b * 2.0;  // first quadrature point at t_n
    const coordinator::StepRecord r = run.step(1.0);
    EXPECT_EQ(r.dt_b, dt_b);
    EXPECT_EQ(r.dt, dt_b);
    EXPECT_EQ(r.limiter, coordinator::Limiter::boundary);
    EXPECT_EQ(r.dt_fluid, 0.04);
    EXPECT_DOUBLE_EQ(r.time, n * dt_b);
    // The load of the step was sampled at t_n, at x_q -+ (h_s / 2) n with n = (-1, 0).
    ASSERT_EQ(structure_model.last_pressures.p_plus.size(), 2u);
    EXPECT_DOUBLE_EQ(structure_model.last_pressures.p_plus[0], 2.0 + (1.0 - 0.01));
    EXPECT_DOUBLE_EQ(structure_model.last_pressures.p_minus[0], 1.0 + y_mid);
  }
  EXPECT_EQ(fluid_model.advances, 3);
  EXPECT_EQ(structure_model.advances, 3);
  // The fluid saw the rod where it was at t_n of the last step.
  EXPECT_DOUBLE_EQ(fluid_model.last_interface.points[1], 2.0 * 2.0 * dt_b);
  EXPECT_DOUBLE_EQ(run.interface().geometry.points[1], 3.0 * 2.0 * dt_b);
}

TEST_F(Protocol, TheFluidLimitsDtWhenTheRodIsSlowAndOutputsClipTheStep) {
  structure_model.vy = 0.1;  // dt_b = 0.5
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  coordinator::RunOptions o;
  o.t_end = 0.1;
  o.output_interval = 0.03;
  o.output_prefix = "unused";
  std::ostringstream progress;
  const auto s = coordinator::run(coupled, o, progress);
  EXPECT_EQ(coupled.time(), 0.1);
  // 0.04 would cross 0.03: steps 0.03 | 0.03 | 0.03 | 0.01 (each output time hit exactly).
  EXPECT_EQ(s.steps, 4);
  EXPECT_EQ(fluid_model.advances, 4);
}

TEST_F(Protocol, HeldPhaseStepsTheFluidOnlyUntilSteady) {
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  coordinator::RunOptions o;
  o.t_end = 0.025;
  o.hold = {true, 10.0, 100, 0.2};  // the fake's residual is 1/n: steady after 6 steps
  std::ostringstream progress;
  const auto s = coordinator::run(coupled, o, progress);
  EXPECT_EQ(s.held_steps, 6);
  EXPECT_EQ(s.steps, 1);
  EXPECT_EQ(structure_model.advances, 1);
  EXPECT_EQ(fluid_model.advances, 7);
  EXPECT_EQ(fluid_model.resting_interfaces, 6);  // the held rod is at rest
}

TEST_F(Protocol, FluidAndStructureAdvanceAtTheSameTime) {
  Rendezvous meet;
  fluid_model.rendezvous = &meet;
  structure_model.rendezvous = &meet;
  FluidPeer fluid(context, "inproc://fluid", quick());
  StructurePeer structure(context, "inproc://structure", quick());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  coupled.step(1.0);
  // Each advance waited inside its solver for the other: both requests were out together.
  EXPECT_TRUE(fluid_model.met);
  EXPECT_TRUE(structure_model.met);
}

TEST_F(Protocol, APeerThatStopsAnsweringTimesOutNamingIt) {
  PeerOptions o = quick();
  o.advance_timeout = std::chrono::milliseconds(300);
  FluidPeer fluid(context, "inproc://fluid", o);
  StructurePeer structure(context, "inproc://structure", o);
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  structure_model.hang = true;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    coupled.step(1.0);
    FAIL() << "the hung structure must time out";
  } catch (const PeerUnavailable& e) {
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(e.code(), ErrorCode::timeout);
    EXPECT_GE(waited, 0.3);
    EXPECT_LT(waited, 1.0);
    EXPECT_NE(std::string(e.what()).find(
                  "structure service 'fake-structure' at inproc://structure did not reply "
                  "within 0.3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(coupled.step(1.0), PeerUnavailable);  // broken for good, no hang
  structure_model.release = true;
}

// A service exits as soon as it has replied to SHUTDOWN; its socket must still deliver that reply
// (it once closed with the reply queued, and a loaded machine's coordinator saw PEER_GONE instead
// of the ack, and failed a finished run). Each round serves on its own context, closed at once as
// at a process's exit, over tcp as between processes.
TEST(Shutdown, TheAckOfAServiceThatExitsAtOnceReachesTheCoordinator) {
  zmq::context_t client_context;
  for (int round = 0; round < 40; ++round) {
    auto server_context = std::make_unique<zmq::context_t>();
    auto socket = std::make_unique<ServerSocket>(*server_context, "tcp://127.0.0.1:*");
    const std::string endpoint = socket->endpoint();
    FakeStructure model;
    ServeResult result{};
    std::thread service([&] {
      result = serve(model, *socket);
      socket.reset();
      server_context.reset();  // zmq_ctx_term: waits for the reply, as a process's exit does
    });
    StructurePeer structure(client_context, endpoint, quick());
    structure.hello();
    EXPECT_NO_THROW(structure.shutdown("run complete")) << "round " << round;
    service.join();
    EXPECT_EQ(result, ServeResult::shutdown);
  }
}

}  // namespace
}  // namespace thinfsi::coupling
