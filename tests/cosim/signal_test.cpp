// A signal that arrives while ZeroMQ sets a socket up (bind, connect, the socket monitor) must
// not end the program: ZeroMQ then fails with EINTR before it has done anything, and the
// transport does it again. Found by the peer_reply fuzzer, whose harness a libFuzzer timer signal
// ended in a bind (docs/reliability.md, "Fuzzing").
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/time.h>

#include <chrono>
#include <optional>
#include <string>
#include <zmq.hpp>

#include "coupling/transport.hpp"

namespace {

volatile sig_atomic_t g_signals = 0;
void count_signal(int) {
  g_signals = g_signals + 1;
}

// SIGALRM every 20 us without SA_RESTART (as the services' own handlers), for the object's
// life. ZeroMQ's threads block every signal, so they arrive on the test's thread.
class FrequentSignals {
 public:
  FrequentSignals() {
    struct sigaction action {};
    action.sa_handler = count_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGALRM, &action, &old_);
    const itimerval every{{0, 20}, {0, 20}};
    setitimer(ITIMER_REAL, &every, nullptr);
  }
  ~FrequentSignals() {
    const itimerval off{};
    setitimer(ITIMER_REAL, &off, nullptr);
    sigaction(SIGALRM, &old_, nullptr);
  }
  FrequentSignals(const FrequentSignals&) = delete;
  FrequentSignals& operator=(const FrequentSignals&) = delete;

 private:
  struct sigaction old_ {};
};

}  // namespace

TEST(Signals, SocketsAreSetUpWhileTimerSignalsArrive) {
  zmq::context_t context;
  g_signals = 0;
  {
    const FrequentSignals signals;
    for (int k = 0; k < 2000; ++k) {
      const std::string endpoint = "inproc://signals-" + std::to_string(k);
      const thinfsi::coupling::ServerSocket server(context, endpoint);
      const thinfsi::coupling::Connection client(context, endpoint, "the signal test's peer");
    }
  }
  EXPECT_GT(g_signals, 100) << "the timer hardly fired: the test shows nothing";
}

TEST(Signals, RequestsAndRepliesGoThroughWhileTimerSignalsArrive) {
  using thinfsi::coupling::Duration;
  zmq::context_t context;
  thinfsi::coupling::ServerSocket server(context, "inproc://signals-exchange");
  thinfsi::coupling::Connection client(context, "inproc://signals-exchange", "the server");
  g_signals = 0;
  {
    const FrequentSignals signals;
    for (int k = 0; k < 2000; ++k) {
      const std::string request = "request " + std::to_string(k);
      client.send(request);
      std::optional<thinfsi::coupling::Incoming> in;
      for (int tries = 0; !in && tries < 100000; ++tries)  // a signal ends a wait early
        in = server.receive(Duration{1000});
      ASSERT_TRUE(in.has_value()) << "request " << k << " never arrived";
      ASSERT_EQ(in->bytes, request);
      server.send("reply " + std::to_string(k));
      ASSERT_EQ(client.receive(Duration{5000}), "reply " + std::to_string(k));
    }
  }
  EXPECT_GT(g_signals, 100) << "the timer hardly fired: the test shows nothing";
}
