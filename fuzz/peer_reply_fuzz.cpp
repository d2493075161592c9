// libFuzzer harness: the coordinator's reply handling (coupling::FluidPeer and StructurePeer).
// A fake service on a thread answers every request over inproc:// with the input's next frame
// (frames.hpp); the first byte of a frame picks the call the peer makes, the rest is the reply.
// Every bad reply must end the call with a CouplingError, never another exception or a crash;
// each input gets fresh peers (so the sequence numbers of a recording's replies fit).
//
// Each input has a ZeroMQ context of its own, ended before the input returns: ZeroMQ frees a
// closed socket later, on its own thread, so with one context for the whole run every input
// would seem to keep memory, and libFuzzer would run it twice and scan the heap for leaks after
// each. Ending the context waits for those frees, so a leak check follows only a real leak.
// The context has no I/O thread (inproc:// needs none), so an input starts two threads, not three.
#include <zmq.hpp>

#include <cerrno>
#include <cstdint>
#include <deque>
#include <string>
#include <thread>
#include <vector>

#include "coupling/peer.hpp"
#include "coupling/uninterrupted.hpp"
#include "frames.hpp"

namespace {

namespace coupling = thinfsi::coupling;

constexpr const char* kEndpoint = "inproc://thinfsi-peer-fuzz";

// Answers each request with the next of `replies` (an empty reply once they run out) until the
// context is shut down.
class FakeService {
 public:
  FakeService(zmq::context_t& context, std::deque<std::string> replies)
      : socket_(context, zmq::socket_type::rep), replies_(std::move(replies)) {
    // a signal (libFuzzer's timers) in bind, recv or send: done again (the first finding)
    coupling::uninterrupted([&] { socket_.bind(kEndpoint); });
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeService() { thread_.join(); }  // after the context's shutdown()

 private:
  void serve() {
    try {
      for (;;) {
        zmq::message_t request;
        if (!coupling::recv_frame(socket_, request, zmq::recv_flags::none)) continue;
        std::string reply;
        if (!replies_.empty()) {
          reply = std::move(replies_.front());
          replies_.pop_front();
        }
        coupling::send_frame(socket_, zmq::buffer(reply), zmq::send_flags::none);
      }
    } catch (const zmq::error_t& e) {
      if (e.num() != ETERM) throw;
    }
    socket_.close();
  }
  zmq::socket_t socket_;
  std::deque<std::string> replies_;  // only the thread touches it once it runs
  std::thread thread_;
};

const coupling::InterfaceGeometry kGeometry{
    {0.0, 0.0, 0.5, 0.1, 1.0, 0.0}, {0, 0, 0, 0, 0, 0}, 0.01};
const coupling::PressureQuery kQuery{{0.2, 0.05, 0.7, 0.05}, {0, 1, 0, 1}, {0.01, 0.01}};
const coupling::Pressures kLoad{{1.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0}};

// One call of the peers, chosen by `op` (fuzz/seeds.cpp maps a recording's requests to these).
constexpr int kOps = 19;
void call(int op, coupling::FluidPeer& fluid, coupling::StructurePeer& structure) {
  switch (op % kOps) {
    case 0:
      fluid.hello();
      break;
    case 1:
      (void)fluid.stable_dt();
      break;
    case 2:
      fluid.set_interface(kGeometry);
      break;
    case 3:
      (void)fluid.pressures(kQuery);
      break;
    case 4:
      (void)fluid.advance(1e-3, 0.0, 1);
      break;
    case 5:
      (void)fluid.restore("checkpoint_00000001.fluid");
      break;
    case 6:
      fluid.output({"out_00001", 0.0, 1});
      break;
    case 7:
      fluid.post_set_interface(kGeometry, kQuery);
      (void)fluid.finish_pressures();
      break;
    case 8:
      structure.hello();
      break;
    case 9:
      (void)structure.interface();
      break;
    case 10:
      structure.set_pressures({{1.0, 1.0}, {1.0, 1.0}});
      break;
    case 11:
      (void)structure.advance(1e-3, 0.0, 1);
      break;
    case 12:
      (void)structure.restore("checkpoint_00000001.structure");
      break;
    case 13: {
      coupling::Advance a{1e-3, 0.0, 1};
      a.load = kLoad;
      structure.post_advance(a);
      (void)structure.finish_advance();
      break;
    }
    case 14:
      structure.checkpoint("checkpoint_00000001.structure");
      break;
    case 15:
      fluid.checkpoint("checkpoint_00000001.fluid");
      break;
    case 16:
      fluid.shutdown("fuzz");
      break;
    case 17:
      structure.output({"out_00001", 0.0, 1});
      break;
    default:
      structure.shutdown("fuzz");
      break;
  }
}

}  // namespace

// At most this many calls an input: a call costs two thread switches, and the inputs the corpus
// grows to (a recorded run's replies are hundreds of frames) made an input 5x slower than a seed
// (docs/reliability.md, "Fuzzing"). 64 calls reach every state of the peers many times over.
constexpr std::size_t kMaxCalls = 64;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<int> ops;
  std::deque<std::string> replies;
  for (std::string_view f : thinfsi::fuzz::frames(data, size)) {
    if (ops.size() == kMaxCalls) break;
    if (f.empty()) continue;
    ops.push_back(static_cast<unsigned char>(f[0]));
    replies.emplace_back(f.substr(1));
  }
  zmq::context_t context(0);  // no I/O thread: inproc:// pipes need none
  {
    FakeService service(context, std::move(replies));
    {
      coupling::PeerOptions options;
      options.hello_timeout = options.call_timeout = options.advance_timeout =
          coupling::Duration{5000};
      coupling::FluidPeer fluid(context, kEndpoint, options);
      coupling::StructurePeer structure(context, kEndpoint, options);
      for (int op : ops) {
        try {
          call(op, fluid, structure);
        } catch (const coupling::CouplingError& e) {
          if (e.code() == coupling::ErrorCode::timeout ||
              e.code() == coupling::ErrorCode::peer_gone)
            thinfsi::fuzz::fail(std::string("the fake service did not answer: ") + e.what());
        }
      }
    }                    // the peers close their sockets
    context.shutdown();  // the service's blocking receive ends (ETERM)
  }                      // the service's thread has closed its socket
  context.close();       // waits until ZeroMQ has freed every socket
  return 0;
}
