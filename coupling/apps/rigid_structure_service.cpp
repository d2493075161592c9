// rigid_structure_service: a rigid polyline with a prescribed constant velocity, served over the
// coupling protocol (docs/protocol.md). Usage:
//   rigid_structure_service --points x0,y0,x1,y1[,...] | --line x0,y0,x1,y1 --nodes N
//                           [--velocity vx,vy] [--thickness h] [--mass-per-length m]
//                           [--name NAME] [--advance-delay S] [common service options, see
//                           service_main.hpp]
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "coupling/service_main.hpp"
#include "rigid_structure.hpp"

namespace {

std::vector<double> numbers(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      out.push_back(std::stod(item));
    } catch (const std::exception&) {
      throw std::invalid_argument(option + ": '" + item + "' is not a number (use a,b,c,...)");
    }
  }
  return out;
}

thinfsi::cosim::RigidStructureSpec parse(const std::vector<std::string>& args) {
  thinfsi::cosim::RigidStructureSpec spec;
  std::vector<double> line;
  int nodes = 2;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 >= args.size()) throw std::invalid_argument("unknown option or missing value: " + a);
    const std::string v = args[++i];
    if (a == "--points") {
      spec.points = numbers(v, a);
    } else if (a == "--line") {
      line = numbers(v, a);
      if (line.size() != 4) throw std::invalid_argument("--line needs x0,y0,x1,y1");
    } else if (a == "--nodes") {
      nodes = std::stoi(v);
    } else if (a == "--velocity") {
      const auto vel = numbers(v, a);
      if (vel.size() != 2) throw std::invalid_argument("--velocity needs vx,vy");
      spec.velocity = {vel[0], vel[1]};
    } else if (a == "--thickness") {
      spec.thickness = std::stod(v);
    } else if (a == "--mass-per-length") {
      spec.mass_per_length = std::stod(v);
    } else if (a == "--advance-delay") {
      spec.advance_delay = std::stod(v);
    } else if (a == "--name") {
      spec.name = v;
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  if (!line.empty()) {
    spec.points = thinfsi::cosim::straight_line(line[0], line[1], line[2], line[3], nodes);
  }
  if (spec.points.empty()) {
    throw std::invalid_argument(
        "give the structure with --points x0,y0,x1,y1,... or --line "
        "x0,y0,x1,y1 --nodes N");
  }
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = thinfsi::cosim::parse_service_args(argc, argv);
    thinfsi::cosim::RigidStructure model(parse(args.rest));
    return thinfsi::cosim::run_service(model, args);
  } catch (const std::exception& e) {
    std::cerr << "rigid_structure_service: " << e.what() << std::endl;
    return 2;
  }
}
