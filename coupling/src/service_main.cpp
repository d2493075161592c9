// Common command line, signals and the serve loop of the service executables.
#include "coupling/service_main.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "coupling/serve.hpp"
#include "coupling/transport.hpp"

namespace thinfsi::cosim {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
}

bool is_local(const std::string& endpoint) {
  for (const char* prefix :
       {"tcp://127.", "tcp://localhost:", "tcp://[::1]:", "ipc://", "inproc://"}) {
    if (endpoint.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

void write_endpoint_file(const std::string& path, const std::string& endpoint) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << endpoint << '\n';
    if (!out) throw std::runtime_error("cannot write the endpoint file " + tmp);
  }
  std::filesystem::rename(tmp, path);  // readers never see a partial file
}

template <class Model>
int run(Model& model, const ServiceCommandLine& args) {
  const auto& stop = install_stop_signals();
  const std::string name = model.info().name;
  try {
    zmq::context_t context;
    // Before the first socket: the I/O thread starts with it.
    if (args.io_cpu >= 0 &&
        zmq_ctx_set(context.handle(), ZMQ_THREAD_AFFINITY_CPU_ADD, args.io_cpu) != 0) {
      throw std::runtime_error("--io-cpu " + std::to_string(args.io_cpu) +
                               ": ZeroMQ refused the I/O thread's affinity (" +
                               zmq_strerror(zmq_errno()) + ")");
    }
    ServerSocket socket(context, args.endpoint);
    const std::string bound = socket.endpoint();
    if (!args.endpoint_file.empty()) write_endpoint_file(args.endpoint_file, bound);
    std::cerr << name << ": listening on " << bound << std::endl;
    ServeOptions options;
    options.stop = &stop;
    options.idle_timeout = Duration{static_cast<long>(args.idle_timeout_s * 1000.0)};
    const ServeResult result = serve(model, socket, options);
    std::cerr << name << ": "
              << (result == ServeResult::shutdown  ? "shut down by the coordinator"
                  : result == ServeResult::stopped ? "stopped by a signal"
                                                   : "idle timeout, exiting")
              << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << name << ": error: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace

ServiceCommandLine parse_service_args(int argc, char** argv) {
  ServiceCommandLine out;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--endpoint") {
      out.endpoint = value();
    } else if (arg == "--endpoint-file") {
      out.endpoint_file = value();
    } else if (arg == "--idle-timeout") {
      out.idle_timeout_s = std::stod(value());
    } else if (arg == "--allow-remote") {
      out.allow_remote = true;
    } else if (arg == "--io-cpu") {
      const std::string v = value();
      std::size_t used = 0;
      int cpu = -1;
      try {
        cpu = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || cpu < 0)
        throw std::invalid_argument("--io-cpu needs a CPU number >= 0; got '" + v + "'");
      out.io_cpu = cpu;
    } else {
      out.rest.push_back(arg);
    }
  }
  if (!out.allow_remote && !is_local(out.endpoint)) {
    throw std::invalid_argument("--endpoint " + out.endpoint +
                                " is not a loopback address; use tcp://127.0.0.1:PORT (or "
                                "tcp://127.0.0.1:* for a free port), or pass --allow-remote");
  }
  return out;
}

const std::atomic<bool>& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return g_stop;
}

int run_service(FluidModel& model, const ServiceCommandLine& args) {
  return run(model, args);
}
int run_service(StructureModel& model, const ServiceCommandLine& args) {
  return run(model, args);
}

}  // namespace thinfsi::cosim
