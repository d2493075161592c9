// ZeroMQ helpers: REQ connections with deadlines and a disconnect monitor, and a REP server.
#include "coupling/transport.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "coupling/errors.hpp"
#include "coupling/uninterrupted.hpp"

namespace thinfsi::coupling {
namespace {

using Clock = std::chrono::steady_clock;

std::string monitor_address() {
  static std::atomic<std::uint64_t> counter{0};
  return "inproc://thinfsi-coupling-monitor-" + std::to_string(counter++);
}

double seconds(Duration d) {
  return static_cast<double>(d.count()) / 1000.0;
}

constexpr int kHandshakeFailures = ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                                   ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                                   ZMQ_EVENT_HANDSHAKE_FAILED_AUTH;

void set_key(zmq::socket_t& s, int option, const std::string& z85) {
  if (zmq_setsockopt(s.handle(), option, z85.c_str(), z85.size() + 1) != 0) throw zmq::error_t();
}

// One monitor event: its id, its value and the peer's address.
struct MonitorEvent {
  std::uint16_t id = 0;
  std::uint32_t value = 0;
  std::string address;
};

bool read_event(zmq::socket_t& monitor, MonitorEvent& out) {
  zmq::message_t frame;
  if (!recv_frame(monitor, frame, zmq::recv_flags::dontwait)) return false;
  out = {};
  if (frame.size() >= 6) {
    std::memcpy(&out.id, frame.data(), sizeof out.id);
    std::memcpy(&out.value, static_cast<const char*>(frame.data()) + 2, sizeof out.value);
  }
  if (frame.more()) {
    zmq::message_t address;
    if (recv_frame(monitor, address, zmq::recv_flags::none)) out.address = address.to_string();
    while (address.more() && recv_frame(monitor, address, zmq::recv_flags::none)) {
    }
  }
  return true;
}

// What a failed handshake means for the run, with the fix.
std::string handshake_problem(const MonitorEvent& e, bool curve, const std::string& key_file) {
  if (e.id == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH)
    return "refused this coordinator's CURVE key: the service was started with the keys of "
           "another run; give every process the same --curve-keys folder (or case key "
           "security.curve_keys)";
  if (e.value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH)
    return curve ? "does not use CURVE but this side does: start the service with --curve-keys"
                 : "uses CURVE and this side does not: give the coordinator --curve-keys (or "
                   "the case key security.curve_keys)";
  if (!curve && e.id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL)
    return "closed the connection during the handshake: it probably uses CURVE and this side "
           "does not: give the coordinator --curve-keys (or the case key security.curve_keys)";
  if (e.value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC ||
      (curve && e.id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL))
    return "failed the CURVE handshake: its key is not " + key_file +
           " of --curve-keys (is this the endpoint of another service, or of another run?), "
           "or it does not use CURVE";
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", e.value);
  return std::string("failed the connection's handshake (ZeroMQ protocol error ") + buf +
         "): is it a thinfsi service, with the same --curve-keys?";
}

}  // namespace

Connection::Connection(zmq::context_t& context, std::string endpoint, std::string peer,
                       ConnectionOptions options)
    : endpoint_(std::move(endpoint)),
      peer_(std::move(peer)),
      socket_(context, zmq::socket_type::dealer),
      monitor_(context, zmq::socket_type::pair) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::heartbeat_ivl, static_cast<int>(options.heartbeat_interval.count()));
  socket_.set(zmq::sockopt::heartbeat_timeout, static_cast<int>(options.heartbeat_timeout.count()));
  if (options.max_message_bytes > 0)
    socket_.set(zmq::sockopt::maxmsgsize, options.max_message_bytes);
  if (options.curve) {
    curve_ = true;
    server_key_file_ = options.curve->server_key_file;
    set_key(socket_, ZMQ_CURVE_SERVERKEY, options.curve->server_public_key);
    set_key(socket_, ZMQ_CURVE_PUBLICKEY, options.curve->own.public_key);
    set_key(socket_, ZMQ_CURVE_SECRETKEY, options.curve->own.secret_key);
  }
  monitor_.set(zmq::sockopt::linger, 0);
  const std::string address = monitor_address();
  uninterrupted([&] {
    if (zmq_socket_monitor(
            socket_.handle(), address.c_str(),
            ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_SUCCEEDED | kHandshakeFailures) != 0) {
      throw zmq::error_t();
    }
  });
  uninterrupted([&] { monitor_.connect(address); });
  uninterrupted([&] { socket_.connect(endpoint_); });
}

Connection::~Connection() {
  zmq_socket_monitor(socket_.handle(), nullptr, 0);  // stop the monitor before closing
}

void Connection::send(std::string_view bytes) {
  drain_monitor();
  if (failure_) fail_again();
  if (disconnected_) fail_gone();
  send_frame(socket_, zmq::const_buffer(), zmq::send_flags::sndmore);  // the REQ-style delimiter
  send_frame(socket_, zmq::buffer(bytes.data(), bytes.size()), zmq::send_flags::none);
  ++outstanding_;
}

std::string Connection::receive(Duration timeout) {
  if (replies_.empty()) {
    if (outstanding_ == 0) throw std::logic_error("Connection::receive: nothing was sent");
    Connection* self = this;
    await_replies(std::span<Connection* const>(&self, 1), timeout, /*first_only=*/true);
  }
  std::string out = std::move(replies_.front());
  replies_.pop_front();
  return out;
}

void Connection::take_replies() {
  // Every reply is [empty delimiter, message]; take all that have arrived.
  zmq::message_t frame;
  while (outstanding_ > 0 && recv_frame(socket_, frame, zmq::recv_flags::dontwait)) {
    while (frame.more() && recv_frame(socket_, frame, zmq::recv_flags::none)) {
    }
    replies_.push_back(frame.to_string());
    --outstanding_;
  }
}

void Connection::drain_monitor() {
  MonitorEvent e;
  while (read_event(monitor_, e)) {
    if (e.id == ZMQ_EVENT_DISCONNECTED) disconnected_ = true;
    if (e.id == ZMQ_EVENT_HANDSHAKE_SUCCEEDED) handshake_ok_ = true;
    if (e.id & kHandshakeFailures) {
      // ZeroMQ retries; a failed handshake fails this connection like a disconnect.
      handshake_failure_ = handshake_problem(e, curve_, server_key_file_);
      disconnected_ = true;
    }
  }
}

void Connection::fail_gone() {
  std::string message = peer_ +
                        " dropped the connection (the process died, was stopped, or closed its "
                        "socket)";
  if (!handshake_failure_.empty()) {
    message = peer_ + " " + handshake_failure_;
  } else if (curve_ && !handshake_ok_) {
    message = peer_ + " dropped the connection during the CURVE handshake: its key is not " +
              server_key_file_ +
              " of --curve-keys (is this the endpoint of another service, or of another run?), "
              "or it does not use CURVE";
  }
  failure_ = ErrorInfo{.code = ErrorCode::peer_gone, .message = message, .origin = peer_};
  throw PeerUnavailable(*failure_);
}

void Connection::fail_timeout(Duration timeout) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", seconds(timeout));
  failure_ = ErrorInfo{.code = ErrorCode::timeout,
                       .message = peer_ + " did not reply within " + buf + " s",
                       .origin = peer_};
  throw PeerUnavailable(*failure_);
}

void Connection::fail_again() const {
  ErrorInfo again = *failure_;
  again.message = "no more requests after an earlier failure: " + again.message;
  throw PeerUnavailable(std::move(again));
}

void await_replies(std::span<Connection* const> connections, Duration timeout, bool first_only) {
  const auto deadline = Clock::now() + timeout;
  for (Connection* c : connections) {
    if (c->failure_) c->fail_again();
  }
  for (;;) {
    std::vector<zmq::pollitem_t> items;
    std::vector<Connection*> waiting;
    for (Connection* c : connections) {
      if (c->outstanding_ == 0 || (first_only && !c->replies_.empty())) continue;
      waiting.push_back(c);
      items.push_back({c->socket_.handle(), 0, ZMQ_POLLIN, 0});
      items.push_back({c->monitor_.handle(), 0, ZMQ_POLLIN, 0});
    }
    if (waiting.empty()) return;
    const auto left = std::chrono::duration_cast<Duration>(deadline - Clock::now());
    try {
      zmq::poll(items.data(), items.size(), std::max(left, Duration{0}));
    } catch (const zmq::error_t& e) {
      // A signal (Ctrl-C) interrupts the wait: wait on; the run loop looks at its stop flag
      // between steps and stops with a checkpoint.
      if (e.num() != EINTR) throw;
      for (zmq::pollitem_t& item : items)
        item.revents = 0;
    }
    for (std::size_t i = 0; i < waiting.size(); ++i) {
      Connection* c = waiting[i];
      const auto answered = [&] {
        return c->outstanding_ == 0 || (first_only && !c->replies_.empty());
      };
      if (items[2 * i].revents & ZMQ_POLLIN) {
        c->take_replies();
        if (answered()) continue;
      }
      if (items[2 * i + 1].revents & ZMQ_POLLIN) {
        c->drain_monitor();
        if (c->disconnected_) {
          // A service that replies and then exits (SHUTDOWN) can have its disconnect seen in
          // the same poll that missed its reply: the reply is queued before the disconnect is
          // signalled, so take it before calling the peer gone.
          c->take_replies();
          if (answered()) continue;
          c->fail_gone();
        }
      }
    }
    if (Clock::now() >= deadline) {
      for (Connection* c : waiting) {
        if (c->outstanding_ > 0 && !(first_only && !c->replies_.empty())) c->fail_timeout(timeout);
      }
    }
  }
}

ServerSocket::ServerSocket(zmq::context_t& context, const std::string& endpoint,
                           ServerOptions options)
    : options_(std::move(options)),
      zap_(options_.curve ? std::make_unique<ZapHandler>(context, options_.curve->clients,
                                                         options_.log, options_.name)
                          : nullptr),
      socket_(context, zmq::socket_type::rep) {
  socket_.set(zmq::sockopt::linger, 0);
  if (options_.max_message_bytes > 0)
    socket_.set(zmq::sockopt::maxmsgsize, options_.max_message_bytes);
  if (options_.curve) {
    socket_.set(zmq::sockopt::curve_server, true);
    set_key(socket_, ZMQ_CURVE_SECRETKEY, options_.curve->own.secret_key);
    socket_.set(zmq::sockopt::zap_domain, "thinfsi");
    monitor_.emplace(context, zmq::socket_type::pair);
    monitor_->set(zmq::sockopt::linger, 0);
    const std::string address = monitor_address();
    uninterrupted([&] {
      if (zmq_socket_monitor(
              socket_.handle(), address.c_str(),
              ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) != 0) {
        throw zmq::error_t();
      }
    });
    uninterrupted([&] { monitor_->connect(address); });
  }
  // ZeroMQ binds to an address or an interface name and takes "localhost" for the latter (and
  // fails with "No such device"); a connect resolves it. Bind what it means: the IPv4 loopback.
  const std::string host = "tcp://localhost:";
  const std::string bound =
      endpoint.rfind(host, 0) == 0 ? "tcp://127.0.0.1:" + endpoint.substr(host.size()) : endpoint;
  uninterrupted([&] { socket_.bind(bound); });
}

std::string ServerSocket::endpoint() const {
  return socket_.get(zmq::sockopt::last_endpoint);
}

void ServerSocket::linger_on_close(Duration timeout) {
  socket_.set(zmq::sockopt::linger, static_cast<int>(timeout.count()));
}

ServerSocket::~ServerSocket() {
  if (monitor_) zmq_socket_monitor(socket_.handle(), nullptr, 0);
}

void ServerSocket::drain_monitor() {
  MonitorEvent e;
  while (read_event(*monitor_, e)) {
    if (!options_.log) continue;
    std::string why;
    if (e.value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
      why = "does not use CURVE (it needs --curve-keys)";
    } else if (e.value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC) {
      why =
          "failed the CURVE handshake (it expects another service's key: it is the coordinator "
          "of another run, or was given this endpoint for another service)";
    } else if (e.id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) {
      why =
          "closed the connection in the CURVE handshake: it has no CURVE keys (it needs "
          "--curve-keys) or other ones";
    } else {
      char code[16];
      std::snprintf(code, sizeof code, "0x%08x", e.value);
      why = std::string("failed the CURVE handshake (ZeroMQ protocol error ") + code +
            "): it has no CURVE keys or other ones, or is not a thinfsi coordinator";
    }
    *options_.log << options_.name << ": refused a connection from " << e.address << ": the client "
                  << why << std::endl;
  }
}

std::optional<Incoming> ServerSocket::receive(Duration timeout) {
  // With CURVE, handshakes are answered (ZAP) and refused ones logged while waiting.
  const auto deadline = Clock::now() + timeout;
  zmq::pollitem_t items[3] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                              {zap_ ? zap_->socket().handle() : nullptr, 0, ZMQ_POLLIN, 0},
                              {monitor_ ? monitor_->handle() : nullptr, 0, ZMQ_POLLIN, 0}};
  const std::size_t count = zap_ ? 3 : 1;
  for (;;) {
    const auto left = std::chrono::duration_cast<Duration>(deadline - Clock::now());
    try {
      zmq::poll(items, count, std::max(left, Duration{0}));
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) return std::nullopt;  // a signal: let the caller look at its flag
      throw;
    }
    if (count > 1 && (items[1].revents & ZMQ_POLLIN)) zap_->handle_pending();
    if (count > 2 && (items[2].revents & ZMQ_POLLIN)) drain_monitor();
    if (items[0].revents & ZMQ_POLLIN) break;
    if (Clock::now() >= deadline) return std::nullopt;
  }
  zmq::message_t frame;
  if (!recv_frame(socket_, frame, zmq::recv_flags::dontwait)) return std::nullopt;
  Incoming in{frame.to_string(), 1};
  while (frame.more()) {
    zmq::message_t extra;
    if (!recv_frame(socket_, extra, zmq::recv_flags::none)) break;
    ++in.frames;
    frame = std::move(extra);
  }
  return in;
}

void ServerSocket::send(std::string_view bytes) {
  send_frame(socket_, zmq::buffer(bytes.data(), bytes.size()), zmq::send_flags::none);
}

}  // namespace thinfsi::coupling
