// fluid_service: the fluid of a coupled case behind the coupling protocol (docs/protocol.md).
//
//   fluid_service --case CASE.textproto [--set key=value]... [--threads N]
//                 [--endpoint E] [--endpoint-file F] [--idle-timeout S] [--allow-remote]
//                 [--io-cpu N]
//
// Reads the fluid part of a thinfsi.CoupledCase, binds E (a free loopback port by default),
// serves until SHUTDOWN, SIGINT or SIGTERM.
#include <cstdlib>
#include <iostream>

#include "common/case_file.hpp"
#include "coupled_case.pb.h"
#include "coupling/service_main.hpp"
#include "fluid_model.hpp"

int main(int argc, char** argv) {
  // OpenMP settings (OMP_WAIT_POLICY, OMP_NUM_THREADS, ...) come from the environment: libgomp
  // reads it before main(), so setting them here would change nothing.
  namespace cosim = thinfsi::cosim;
  cosim::ServiceCommandLine args;
  std::string case_path;
  std::vector<std::string> overrides;
  int threads = -1;
  try {
    args = cosim::parse_service_args(argc, argv);
    for (std::size_t k = 0; k < args.rest.size(); ++k) {
      const std::string& a = args.rest[k];
      auto value = [&]() -> std::string {
        if (k + 1 >= args.rest.size()) throw std::invalid_argument(a + " needs a value");
        return args.rest[++k];
      };
      if (a == "--case")
        case_path = value();
      else if (a == "--set")
        overrides.push_back(value());
      else if (a == "--threads")
        threads = std::stoi(value());
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (case_path.empty()) throw std::invalid_argument("--case CASE.textproto is required");
  } catch (const std::exception& e) {
    std::cerr << "fluid_service: " << e.what()
              << "\nusage: fluid_service --case CASE.textproto [--set key=value]... [--threads N] "
                 "[--endpoint E] [--endpoint-file F] [--idle-timeout S] [--io-cpu N]\n";
    return 2;
  }
  std::unique_ptr<fluid_service::CoupledFluid> model;
  try {
    thinfsi::CoupledCase c;
    common::load_text_proto(case_path, c);
    for (const auto& o : overrides)
      common::apply_override(c, o);
    fluid_app::FluidSetup setup = fluid_app::fluid_setup_from(c, case_path);
    if (threads >= 0) setup.options.threads = threads;
    model = std::make_unique<fluid_service::CoupledFluid>(setup);
  } catch (const std::exception& e) {
    std::cerr << "fluid_service: " << e.what() << "\n";
    return 2;
  }
  return cosim::run_service(*model, args);
}
