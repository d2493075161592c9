// Fake participants for the protocol tests: a fluid with a known pressure field and stable dt,
// a structure moving with a known velocity, a rendezvous that proves two advances overlap, and a
// progress stream that stops a run.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <thread>

#include "coupling/models.hpp"
#include "coupling/peer.hpp"
#include "coupling/serve.hpp"

namespace thinfsi::coupling::testing {

// Two parties meet here; arrive() says whether the other one came within the timeout.
class Rendezvous {
 public:
  bool arrive(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ++arrived_;
    cv_.notify_all();
    return cv_.wait_for(lock, timeout, [&] { return arrived_ >= 2; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int arrived_ = 0;
};

// Known fields: p_plus(x, y) = 2 + x at the sample point x_q + offset n, p_minus = 1 + y at
// x_q - offset n.
class FakeFluid : public FluidModel {
 public:
  double dt_cfl = 0.04;
  FluidGridInfo grid{0.1, 0.05, 52, 96, 0.0, 0.0};
  Rendezvous* rendezvous = nullptr;
  std::atomic<bool> met{false};
  std::atomic<bool> fail_pressures{false};
  std::atomic<int> fail_pressure_call{0};  // fail that pressure request (1, 2, ...); 0: none
  int pressure_calls = 0;
  InterfaceGeometry last_interface;
  int advances = 0;
  double time = 0.0;

  SolverInfo info() const override {
    return {Role::fluid, "fake-fluid", "1.0", {"output"}, grid, std::nullopt};
  }
  int resting_interfaces = 0;  // set_interface calls with every velocity zero
  void set_interface(const InterfaceGeometry& g) override {
    last_interface = g;
    bool resting = true;
    for (double v : g.velocities)
      resting = resting && v == 0.0;
    resting_interfaces += resting ? 1 : 0;
  }
  double stable_dt() override { return dt_cfl; }
  Pressures pressures(const PressureQuery& q) override {
    ++pressure_calls;
    if (fail_pressures || pressure_calls == fail_pressure_call)
      throw std::runtime_error("interpolation stencil left the grid");
    Pressures p;
    for (std::size_t k = 0; k < q.offsets.size(); ++k) {
      const double x = q.points[2 * k], y = q.points[2 * k + 1];
      const double nx = q.normals[2 * k], ny = q.normals[2 * k + 1], h = q.offsets[k];
      p.p_plus.push_back(2.0 + (x + h * nx));
      p.p_minus.push_back(1.0 + (y - h * ny));
    }
    return p;
  }
  StepInfo advance(double dt) override {
    if (rendezvous) met = rendezvous->arrive(std::chrono::milliseconds(2000));
    time += dt;
    ++advances;
    return {time, advances,
            residual_drop > 0.0 ? std::pow(residual_drop, -advances) : 1.0 / advances};
  }
  double residual_drop = 0.0;  // > 0: the residual of step n is residual_drop^-n instead of 1/n
  void output(const Output&) override {}
};

// A straight plate from (1, 0) to (1, 1), nodes moving with a constant velocity.
class FakeStructure : public StructureModel {
 public:
  double vx = 0.0, vy = 2.0;
  std::vector<double> points{1.0, 0.0, 1.0, 0.5, 1.0, 1.0};
  double thickness = 0.02;
  Rendezvous* rendezvous = nullptr;
  std::atomic<bool> met{false};
  std::atomic<bool> hang{false};  // advance blocks until release is set
  std::atomic<bool> release{false};
  Pressures last_pressures;
  int advances = 0;
  double time = 0.0;

  SolverInfo info() const override {
    return {Role::structure, "fake-structure",           "1.0", {},
            std::nullopt,    StructureInfo{3, thickness}};
  }
  InterfaceGeometry interface() const override {
    InterfaceGeometry g{points, {}, thickness};
    for (std::size_t i = 0; i < points.size(); i += 2) {
      g.velocities.push_back(vx);
      g.velocities.push_back(vy);
    }
    return g;
  }
  Quadrature quadrature() const override {  // segment midpoints, normal = tangent turned +90
    Quadrature q;
    for (std::size_t i = 0; i + 3 < points.size(); i += 2) {
      q.points.push_back(0.5 * (points[i] + points[i + 2]));
      q.points.push_back(0.5 * (points[i + 1] + points[i + 3]));
      q.normals.push_back(-1.0);
      q.normals.push_back(0.0);
    }
    return q;
  }
  void set_pressures(const Pressures& p) override { last_pressures = p; }
  StepInfo advance(double dt) override {
    if (rendezvous) met = rendezvous->arrive(std::chrono::milliseconds(2000));
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (hang && !release && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    for (std::size_t i = 0; i < points.size(); i += 2) {
      points[i] += vx * dt;
      points[i + 1] += vy * dt;
    }
    time += dt;
    return {time, ++advances, 0.0};
  }
  Energies energies() const override { return {0.5 * (vx * vx + vy * vy), 0.0, 0.0}; }
  void output(const Output&) override {}
};

// Serves a model on a thread until the fixture ends. The socket is bound here, before any
// client connects.
class ServedModel {
 public:
  // `case_digest`: the digest of the case the service parsed (ServeOptions::case_digest).
  template <class Model>
  ServedModel(zmq::context_t& context, Model& model, const std::string& endpoint,
              std::string case_digest = {})
      : socket_(context, endpoint), endpoint_(socket_.endpoint()) {
    thread_ = std::thread([this, &model, digest = std::move(case_digest)] {
      ServeOptions o;
      o.stop = &stop_;
      o.case_digest = digest;
      o.poll_interval = std::chrono::milliseconds(10);
      serve(model, socket_, o);
    });
  }
  ~ServedModel() {
    stop_ = true;
    thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }

 private:
  std::atomic<bool> stop_{false};
  ServerSocket socket_;
  std::string endpoint_;
  std::thread thread_;
};

// A progress stream that raises the stop flag once a given line has been written: the way to
// stop a run between a step and the loop's next look at the flag, as Ctrl-C may.
class StopOnLine : public std::streambuf {
 public:
  StopOnLine(std::atomic<bool>& stop, std::string needle)
      : stop_(stop), needle_(std::move(needle)) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return 0;
    if (c == '\n') {
      if (line_.find(needle_) != std::string::npos) stop_ = true;
      line_.clear();
    } else {
      line_ += char(c);
    }
    return c;
  }

 private:
  std::atomic<bool>& stop_;
  std::string needle_, line_;
};

// Peer deadlines short enough for tests (a hung fake fails the test in seconds, not minutes).
inline PeerOptions quick() {
  PeerOptions o;
  o.hello_timeout = o.call_timeout = o.advance_timeout = std::chrono::milliseconds(2000);
  return o;
}

}  // namespace thinfsi::coupling::testing
