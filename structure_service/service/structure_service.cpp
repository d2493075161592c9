// structure_service: the rod of a coupled case behind the coupling protocol (docs/protocol.md).
//
//   structure_service --case CASE.textproto [--set key=value]...
//                     [--endpoint E] [--endpoint-file F] [--idle-timeout S] [--allow-remote]
//                     [--io-cpu N]
//
// Reads the `structure` part of a thinfsi.CoupledCase (the rod's material, section, geometry,
// supports and Newmark parameters), binds E, serves until SHUTDOWN, SIGINT or SIGTERM.
#include <iostream>

#include "common/case_file.hpp"
#include "coupled_case.pb.h"
#include "coupling/service_main.hpp"
#include "rod_model.hpp"

int main(int argc, char** argv) {
  namespace cosim = thinfsi::cosim;
  cosim::ServiceCommandLine args;
  std::string case_path;
  std::vector<std::string> overrides;
  try {
    args = cosim::parse_service_args(argc, argv);
    for (std::size_t k = 0; k < args.rest.size(); ++k) {
      const std::string& a = args.rest[k];
      if (k + 1 >= args.rest.size()) throw std::invalid_argument(a + ": unknown or missing value");
      if (a == "--case")
        case_path = args.rest[++k];
      else if (a == "--set")
        overrides.push_back(args.rest[++k]);
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (case_path.empty()) throw std::invalid_argument("--case CASE.textproto is required");
  } catch (const std::exception& e) {
    std::cerr << "structure_service: " << e.what()
              << "\nusage: structure_service --case CASE.textproto [--set key=value]... "
                 "[--endpoint E] [--endpoint-file F] [--idle-timeout S] [--io-cpu N]\n";
    return 2;
  }
  std::unique_ptr<structure_service::CoupledRod> model;
  try {
    thinfsi::CoupledCase c;
    common::load_text_proto(case_path, c);
    for (const auto& o : overrides)
      common::apply_override(c, o);
    model = std::make_unique<structure_service::CoupledRod>(
        structure_service::rod_params_of(c, case_path));
  } catch (const std::exception& e) {
    std::cerr << "structure_service: " << e.what() << "\n";
    return 2;
  }
  return cosim::run_service(*model, args);
}
