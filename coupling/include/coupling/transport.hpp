// ZeroMQ helpers: the lowest layer. Bytes in, bytes out, with a deadline on every receive.
//
// The coordinator holds one Connection per service; a service holds one ServerSocket (a REP
// socket). A Connection is a DEALER socket that speaks to the REP socket exactly like a REQ
// socket would (an empty delimiter frame, then the message), except that it may pipeline: send
// several requests, then collect the replies, which come back in order. Each Connection is
// watched by a ZeroMQ socket monitor and sends ZMTP heartbeats, so a service that dies or
// freezes is reported within seconds, not only when the request's own deadline passes.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <zmq.hpp>

#include "coupling/curve.hpp"
#include "coupling/messages.hpp"

namespace thinfsi::coupling {

using Duration = std::chrono::milliseconds;

struct ConnectionOptions {
  Duration heartbeat_interval{1000};  // ZMTP PING every interval (tcp only)
  Duration heartbeat_timeout{3000};   // no traffic for this long: the connection is dropped
  // CURVE (docs/security.md): encrypt and authenticate with these keys; none: plain text.
  std::optional<CurveClientKeys> curve;
  std::int64_t max_message_bytes = 0;  // > 0: ZMQ_MAXMSGSIZE (a larger reply drops the connection)
};

class Connection {
 public:
  // Connects to `endpoint` (e.g. "tcp://127.0.0.1:5601" or "inproc://fluid"); `peer` names the
  // service in error messages ("fluid service at tcp://...").
  Connection(zmq::context_t& context, std::string endpoint, std::string peer,
             ConnectionOptions options = {});
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Sends one request (without waiting for the replies of earlier ones). Throws PeerUnavailable
  // if the connection is broken (an earlier timeout or disconnect).
  void send(std::string_view bytes);

  // The reply to the oldest request not yet received; waits up to `timeout` for all outstanding
  // replies. Throws PeerUnavailable on timeout or disconnect; the connection is then broken for
  // good (the coordinator stops the run).
  std::string receive(Duration timeout);

  std::size_t outstanding() const { return outstanding_ + replies_.size(); }

  const std::string& endpoint() const { return endpoint_; }
  const std::string& peer() const { return peer_; }
  void set_peer(std::string peer) { peer_ = std::move(peer); }
  bool broken() const { return failure_.has_value(); }

 private:
  friend void await_replies(std::span<Connection* const>, Duration, bool);
  void drain_monitor();                  // reads pending monitor events
  void take_replies();                   // moves the replies that have arrived to replies_
  [[noreturn]] void fail_gone();         // marks broken, throws PEER_GONE (or the handshake's)
  [[noreturn]] void fail_again() const;  // throws the first failure again
  [[noreturn]] void fail_timeout(Duration timeout);

  std::string endpoint_;
  std::string peer_;
  zmq::socket_t socket_;
  zmq::socket_t monitor_;
  std::size_t outstanding_ = 0;      // requests sent whose reply has not arrived
  std::deque<std::string> replies_;  // arrived, not yet taken by receive()
  bool disconnected_ = false;
  bool curve_ = false;
  std::string server_key_file_;  // with CURVE: the service key it expects, for messages
  bool handshake_ok_ = false;
  std::string handshake_failure_;     // why the last handshake failed; empty: none did
  std::optional<ErrorInfo> failure_;  // the first failure; the connection is unusable after it
};

// Waits until every outstanding reply of every connection has arrived (receive() then returns
// at once), polling them all together; throws PeerUnavailable naming the first one that drops or
// is late. With `first_only`, until each connection has at least its next reply (a pipelined
// request's reply is then taken while later requests are still being served).
void await_replies(std::span<Connection* const> connections, Duration timeout,
                   bool first_only = false);

// A received request: its first frame and how many frames it had (a protocol message has one).
struct Incoming {
  std::string bytes;
  std::size_t frames = 1;
};

struct ServerOptions {
  // CURVE (docs/security.md): encrypt, and admit only the listed client keys (through a ZAP
  // handler on the context: one CURVE server per context); none: plain text, anyone connects.
  std::optional<CurveServerKeys> curve;
  std::int64_t max_message_bytes = 0;  // > 0: ZMQ_MAXMSGSIZE (a larger request drops its client)
  std::ostream* log = nullptr;         // refused connections are reported here
  std::string name = "service";        // names this service in the log
};

class ServerSocket {
 public:
  // Binds a REP socket to `endpoint`; "tcp://127.0.0.1:*" picks a free port (see endpoint()).
  ServerSocket(zmq::context_t& context, const std::string& endpoint, ServerOptions options = {});
  ~ServerSocket();
  ServerSocket(const ServerSocket&) = delete;
  ServerSocket& operator=(const ServerSocket&) = delete;

  // The endpoint actually bound (ZMQ_LAST_ENDPOINT), e.g. "tcp://127.0.0.1:40123".
  std::string endpoint() const;

  // Waits up to `timeout` for a request; nullopt if none arrived.
  std::optional<Incoming> receive(Duration timeout);

  // Sends the reply to the last request (exactly one per request).
  void send(std::string_view bytes);

  // How long closing the socket waits for replies not yet on the wire. The default, 0, drops
  // them (a service whose coordinator is gone does not wait on it); serve() sets a bounded wait
  // after its SHUTDOWN reply, which the coordinator waits for.
  void linger_on_close(Duration timeout);

 private:
  void drain_monitor();
  ServerOptions options_;
  std::unique_ptr<ZapHandler> zap_;  // with CURVE: before the socket, which it must outlive
  zmq::socket_t socket_;
  std::optional<zmq::socket_t> monitor_;  // with CURVE: handshake failures, for the log
};

}  // namespace thinfsi::coupling
