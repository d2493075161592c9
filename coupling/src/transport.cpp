// ZeroMQ helpers: REQ connections with deadlines and a disconnect monitor, and a REP server.
#include "coupling/transport.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "coupling/errors.hpp"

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
  monitor_.set(zmq::sockopt::linger, 0);
  const std::string address = monitor_address();
  if (zmq_socket_monitor(socket_.handle(), address.c_str(), ZMQ_EVENT_DISCONNECTED) != 0) {
    throw zmq::error_t();
  }
  monitor_.connect(address);
  socket_.connect(endpoint_);
}

Connection::~Connection() {
  zmq_socket_monitor(socket_.handle(), nullptr, 0);  // stop the monitor before closing
}

void Connection::send(std::string_view bytes) {
  drain_monitor();
  if (failure_) fail_again();
  if (disconnected_) fail_gone();
  socket_.send(zmq::message_t(), zmq::send_flags::sndmore);  // the REQ-style delimiter
  socket_.send(zmq::buffer(bytes.data(), bytes.size()), zmq::send_flags::none);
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

void Connection::drain_monitor() {
  zmq::message_t event;
  while (monitor_.recv(event, zmq::recv_flags::dontwait)) {
    std::uint16_t id = 0;
    if (event.size() >= sizeof id) std::memcpy(&id, event.data(), sizeof id);
    while (event.more() && monitor_.recv(event, zmq::recv_flags::dontwait)) {
    }
    if (id == ZMQ_EVENT_DISCONNECTED) disconnected_ = true;
  }
}

void Connection::fail_gone() {
  failure_ = ErrorInfo{.code = ErrorCode::peer_gone,
                       .message = peer_ +
                                  " dropped the connection (the process died, was "
                                  "stopped, or closed its socket)",
                       .origin = peer_};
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
      if (items[2 * i].revents & ZMQ_POLLIN) {
        // Every reply is [empty delimiter, message]; take all that have arrived.
        zmq::message_t frame;
        while (c->outstanding_ > 0 && c->socket_.recv(frame, zmq::recv_flags::dontwait)) {
          while (frame.more() && c->socket_.recv(frame, zmq::recv_flags::none)) {
          }
          c->replies_.push_back(frame.to_string());
          --c->outstanding_;
        }
        if (c->outstanding_ == 0 || (first_only && !c->replies_.empty())) continue;
      }
      if (items[2 * i + 1].revents & ZMQ_POLLIN) {
        c->drain_monitor();
        if (c->disconnected_) c->fail_gone();
      }
    }
    if (Clock::now() >= deadline) {
      for (Connection* c : waiting) {
        if (c->outstanding_ > 0 && !(first_only && !c->replies_.empty())) c->fail_timeout(timeout);
      }
    }
  }
}

ServerSocket::ServerSocket(zmq::context_t& context, const std::string& endpoint)
    : socket_(context, zmq::socket_type::rep) {
  socket_.set(zmq::sockopt::linger, 0);
  // ZeroMQ binds to an address or an interface name and takes "localhost" for the latter (and
  // fails with "No such device"); a connect resolves it. Bind what it means: the IPv4 loopback.
  const std::string host = "tcp://localhost:";
  socket_.bind(endpoint.rfind(host, 0) == 0 ? "tcp://127.0.0.1:" + endpoint.substr(host.size())
                                            : endpoint);
}

std::string ServerSocket::endpoint() const {
  return socket_.get(zmq::sockopt::last_endpoint);
}

std::optional<Incoming> ServerSocket::receive(Duration timeout) {
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  try {
    zmq::poll(&item, 1, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return std::nullopt;  // a signal: let the caller look at its flag
    throw;
  }
  if (!(item.revents & ZMQ_POLLIN)) return std::nullopt;
  zmq::message_t frame;
  if (!socket_.recv(frame, zmq::recv_flags::dontwait)) return std::nullopt;
  Incoming in{frame.to_string(), 1};
  while (frame.more()) {
    zmq::message_t extra;
    if (!socket_.recv(extra, zmq::recv_flags::none)) break;
    ++in.frames;
    frame = std::move(extra);
  }
  return in;
}

void ServerSocket::send(std::string_view bytes) {
  socket_.send(zmq::buffer(bytes.data(), bytes.size()), zmq::send_flags::none);
}

}  // namespace thinfsi::coupling
