// Real service processes over localhost tcp: the C++ rigid structure and the Python membrane
// answer a coordinator driving a fake fluid; a killed service stops the coordinator quickly.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "child_process.hpp"
#include "coordinator/explicit_staggered.hpp"
#include "coupling/codec.hpp"
#include "fakes.hpp"

namespace thinfsi::coupling {
namespace {

namespace fs = std::filesystem;
using testing::ChildProcess;
using testing::FakeFluid;
using testing::ServedModel;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A structure service started for one test, bound to a free loopback port.
struct Service {
  fs::path dir;
  std::unique_ptr<ChildProcess> process;
  std::string endpoint;

  Service(const std::string& kind, std::vector<std::string> extra) {
    dir =
        fs::temp_directory_path() / ("thinfsi-cosim-" + std::to_string(::getpid()) + "-" + kind +
                                     "-" + std::to_string(Clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
    std::vector<std::string> argv;
    if (kind == "rigid") {
      argv = {THINFSI_RIGID_SERVICE, "--line", "1,0,1,1", "--nodes", "5", "--velocity", "0,2",
              "--thickness",         "0.02",   "--name",  "rigid"};
    } else {
      argv = {THINFSI_PYTHON,
              THINFSI_PYTHON_SOLVER,
              "--proto-dir",
              THINFSI_PYTHON_PROTO_DIR,
              "--line",
              "1,0,1,1",
              "--nodes",
              "11",
              "--tension",
              "100",
              "--mass-per-length",
              "1",
              "--thickness",
              "0.02",
              "--name",
              "membrane"};
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    for (const char* a : {"--endpoint", "tcp://127.0.0.1:*", "--endpoint-file"})
      argv.push_back(a);
    argv.push_back((dir / "endpoint").string());
    argv.push_back("--idle-timeout");  // never an orphan, even if a test dies
    argv.push_back("60");
    process = std::make_unique<ChildProcess>(argv);
    endpoint = testing::wait_for_endpoint(dir / "endpoint", *process, std::chrono::seconds(15));
  }
  ~Service() {
    process.reset();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// A peer that can send any message, to play a confused coordinator.
class RawPeer : public Peer {
 public:
  using Peer::call;
  using Peer::Peer;
};

PeerOptions patient() {
  PeerOptions o;
  o.hello_timeout = o.call_timeout = std::chrono::milliseconds(5000);
  o.advance_timeout = std::chrono::milliseconds(60'000);  // only the disconnect can be fast
  return o;
}

class RealServices : public ::testing::TestWithParam<const char*> {
 protected:
  zmq::context_t context;
  FakeFluid fluid_model;
  ServedModel fluid_service{context, fluid_model, "inproc://fluid"};
};

TEST_P(RealServices, AnswerAHandshakeAndCoupledSteps) {
  Service service(GetParam(), {});
  FluidPeer fluid(context, "inproc://fluid", patient());
  StructurePeer structure(context, service.endpoint, patient());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  EXPECT_EQ(structure.info().role, Role::structure);
  for (int n = 0; n < 5; ++n) {
    const auto r = coupled.step(1.0);
    EXPECT_GT(r.dt, 0.0);
    EXPECT_LE(r.dt, std::min({r.dt_fluid, r.dt_b, r.dt_structure}));
    if (std::string(GetParam()) == "rigid") {
      EXPECT_EQ(r.dt_b, 0.05 / 2.0);  // min(dx, dy) / |v| of the prescribed motion
      EXPECT_EQ(r.dt, r.dt_b);
    }
  }
  EXPECT_EQ(fluid_model.advances, 5);
  EXPECT_GT(coupled.time(), 0.0);
  structure.shutdown("test done");
  EXPECT_EQ(service.process->wait_exit(std::chrono::seconds(5)), 0);
}

TEST_P(RealServices, CheckpointRestoreAndOutput) {
  Service service(GetParam(), {});
  FluidPeer fluid(context, "inproc://fluid", patient());
  StructurePeer structure(context, service.endpoint, patient());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  coupled.step(1.0);
  coupled.step(1.0);
  const fs::path checkpoint = service.dir / "state";
  structure.checkpoint(checkpoint.string());
  const InterfaceState saved = coupled.interface();
  const double t_saved = coupled.time();
  coupled.step(1.0);
  EXPECT_NE(coupled.interface().geometry.points, saved.geometry.points);
  const Advanced back = structure.restore(checkpoint.string());
  EXPECT_EQ(back.step.step, 2);
  EXPECT_DOUBLE_EQ(back.step.time, t_saved);
  EXPECT_EQ(back.interface->geometry.points, saved.geometry.points);
  structure.output(Output{(service.dir / "out").string(), t_saved, 2});
  EXPECT_TRUE(fs::exists(service.dir / "out.structure.csv"));
  try {
    structure.restore((service.dir / "missing").string());
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_EQ(e.code(), ErrorCode::model_failure);
  }
}

TEST_P(RealServices, RefuseMalformedBytesAndOtherVersionsWithClearErrors) {
  Service service(GetParam(), {});
  Connection raw(context, service.endpoint, "raw");
  raw.send("\x0a\x05garbage-that-is-not-protobuf");
  const Message reply = decode(raw.receive(std::chrono::seconds(5)));
  ASSERT_EQ(reply.kind(), Kind::error);
  EXPECT_EQ(std::get<Error>(reply.body).info.code, ErrorCode::malformed);
  EXPECT_NE(std::get<Error>(reply.body).info.origin.find("structure '"), std::string::npos);

  PeerOptions o = patient();
  o.protocol_version = 7;
  o.client_name = "coordinator-v7";
  StructurePeer future(context, service.endpoint, o);
  try {
    future.hello();
    FAIL();
  } catch (const VersionMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("'coordinator-v7' speaks protocol version 7"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("speaks version 1"), std::string::npos) << e.what();
    std::cerr << "coordinator error: " << e.what() << "\n";
  }
  StructurePeer ok(context, service.endpoint, patient());
  EXPECT_FALSE(ok.hello().name.empty());    // still serving after both refusals
  EXPECT_TRUE(service.process->running());  // nothing crashed it
}

TEST_P(RealServices, AKilledServiceStopsTheCoordinatorWithinSeconds) {
  // The service takes 1 s per advance; it is killed in the middle of one.
  Service service(GetParam(), {"--advance-delay", "1.0"});
  FluidPeer fluid(context, "inproc://fluid", patient());
  StructurePeer structure(context, service.endpoint, patient());
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    service.process->kill(SIGKILL);
  });
  const auto t0 = Clock::now();
  try {
    coupled.step(1.0);
    ADD_FAILURE() << "the step must fail";
  } catch (const PeerUnavailable& e) {
    EXPECT_EQ(e.code(), ErrorCode::peer_gone);
    std::cerr << "coordinator error: " << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find("structure service '"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(service.endpoint), std::string::npos) << e.what();
  }
  killer.join();
  EXPECT_LT(since(t0), 3.0);
}

TEST_P(RealServices, AFrozenServiceIsDroppedByTheHeartbeat) {
  Service service(GetParam(), {});
  PeerOptions o = patient();
  o.connection.heartbeat_interval = std::chrono::milliseconds(200);
  o.connection.heartbeat_timeout = std::chrono::milliseconds(1000);
  FluidPeer fluid(context, "inproc://fluid", patient());
  StructurePeer structure(context, service.endpoint, o);
  coordinator::ExplicitStaggered coupled(fluid, structure);
  coupled.start();
  coupled.step(1.0);
  service.process->kill(SIGSTOP);  // alive but answering nothing, not even ZMTP pings
  const auto t0 = Clock::now();
  EXPECT_THROW(coupled.step(1.0), PeerUnavailable);
  EXPECT_LT(since(t0), 3.0);
  service.process->kill(SIGCONT);
}

TEST_P(RealServices, ExitCleanlyOnSigterm) {
  Service service(GetParam(), {});
  StructurePeer structure(context, service.endpoint, patient());
  structure.hello();
  service.process->kill(SIGTERM);
  EXPECT_EQ(service.process->wait_exit(std::chrono::seconds(3)), 0);
}

INSTANTIATE_TEST_SUITE_P(Cosim, RealServices, ::testing::Values("rigid", "python"));

}  // namespace
}  // namespace thinfsi::coupling
