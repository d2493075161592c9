// What every service executable shares: the common command-line options, SIGINT/SIGTERM
// handling and the serve loop on a bound socket. A service main parses its own options from
// ServiceCommandLine::rest, builds its model and calls run_service().
//
// Common options:
//   --endpoint E       bind here (default tcp://127.0.0.1:*, a free loopback port)
//   --endpoint-file F  write the bound endpoint to F once listening (for launchers and tests)
//   --idle-timeout S   exit after S seconds without a request (default 0: never)
//   --allow-remote     permit a non-loopback tcp endpoint
//   --io-cpu N         run ZeroMQ's I/O thread on CPU N only (a launcher keeps it off the cores
//                      the solver's threads compute on; default: anywhere)
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "coupling/models.hpp"

namespace thinfsi::cosim {

struct ServiceCommandLine {
  std::string endpoint = "tcp://127.0.0.1:*";
  std::string endpoint_file;
  double idle_timeout_s = 0.0;
  bool allow_remote = false;
  int io_cpu = -1;                // >= 0: ZMQ_THREAD_AFFINITY_CPU_ADD for the I/O thread
  std::vector<std::string> rest;  // the options the common parser does not know
};

// Throws std::invalid_argument with a message saying what is wrong and how to fix it.
ServiceCommandLine parse_service_args(int argc, char** argv);

// SIGINT and SIGTERM set the returned flag (serve() then returns within its poll interval).
const std::atomic<bool>& install_stop_signals();

// Binds, writes the endpoint file, serves until SHUTDOWN, a signal or the idle timeout.
// Returns the process exit status: 0 on a clean stop, 1 on a failure (printed to stderr).
int run_service(FluidModel& model, const ServiceCommandLine& args);
int run_service(StructureModel& model, const ServiceCommandLine& args);

}  // namespace thinfsi::cosim
