// ZeroMQ calls that a signal cannot break. bind, connect, zmq_socket_monitor, send and recv first
// process the socket's pending commands, and a signal (Ctrl-C, a profiler's or a fuzzer's timer)
// arriving then makes them fail with EINTR before they have done anything: they are done again.
// (A wait, zmq::poll, is left to its callers: a service looks at its stop flag after a signal.)
// tests/cosim/signal_test.cpp; fuzz/peer_reply_fuzz.cpp uses them too.
#pragma once

#include <cerrno>
#include <zmq.hpp>

namespace thinfsi::coupling {

template <class Call>
auto uninterrupted(Call call) {
  for (;;) {
    try {
      return call();
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
  }
}

// A socket's recv and send, done again after a signal (with EINTR nothing was taken or sent).
inline zmq::recv_result_t recv_frame(zmq::socket_t& socket, zmq::message_t& frame,
                                     zmq::recv_flags flags) {
  return uninterrupted([&] { return socket.recv(frame, flags); });
}
inline zmq::send_result_t send_frame(zmq::socket_t& socket, zmq::const_buffer bytes,
                                     zmq::send_flags flags) {
  return uninterrupted([&] { return socket.send(bytes, flags); });
}

}  // namespace thinfsi::coupling
