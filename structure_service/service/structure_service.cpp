// structure_service: the rod of a coupled case behind the coupling protocol (docs/protocol.md).
//
//   structure_service --case CASE.textproto [--set key=value]...
//                     [--endpoint E] [--endpoint-file F] [--idle-timeout S] [--allow-remote]
//
// Reads the `structure` part of a thinfsi.CoupledCase (the rod's material, section, geometry,
// supports and Newmark parameters), binds E, serves until SHUTDOWN, SIGINT or SIGTERM.
#include <iostream>

#include "common/case_file.hpp"
#include "coupled_case.pb.h"
#include "coupling/service_main.hpp"
#include "rod_case.hpp"
#include "rod_case.pb.h"
#include "rod_model.hpp"

namespace {

// The rod part of a coupled case as a standalone rod case, so that it is checked by the same
// code (rod_app) with the same messages. The time step and end come from the coordinator.
thinfsi::RodCase rod_case_of(const thinfsi::CoupledCase& c) {
  const auto& s = c.structure();
  thinfsi::RodCase r;
  r.set_name(c.name());
  *r.mutable_material() = s.material();
  *r.mutable_section() = s.section();
  *r.mutable_geometry() = s.geometry();
  *r.mutable_supports() = s.supports();
  *r.mutable_newmark() = s.newmark();
  r.mutable_newmark()->set_dt(1.0);  // not used: the coordinator sets each step's dt
  r.mutable_newmark()->set_end_time(1.0);
  r.set_quadrature_points_per_element(s.quadrature_points_per_element());
  r.mutable_output()->set_path("unused.h5");
  r.mutable_output()->set_interval(1);
  return r;
}

}  // namespace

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
                 "[--endpoint E] [--endpoint-file F] [--idle-timeout S]\n";
    return 2;
  }
  std::unique_ptr<structure_service::CoupledRod> model;
  try {
    thinfsi::CoupledCase c;
    common::load_text_proto(case_path, c);
    for (const auto& o : overrides)
      common::apply_override(c, o);
    const rod_app::RodSetup setup =
        rod_app::parse_rod_case(common::to_text(rod_case_of(c)), case_path + " (structure)");
    model = std::make_unique<structure_service::CoupledRod>(setup.params);
  } catch (const std::exception& e) {
    std::cerr << "structure_service: " << e.what() << "\n";
    return 2;
  }
  return cosim::run_service(*model, args);
}
