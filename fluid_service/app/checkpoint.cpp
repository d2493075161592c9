#include "checkpoint.hpp"

#include <stdexcept>

#include "common/h5.hpp"

namespace fluid_app {
namespace {
const char* kNames[4] = {"state/rho", "state/rho_u", "state/rho_v", "state/rho_E"};
}

void write_checkpoint(const fluid::Solver& solver, const std::string& path,
                      const std::vector<std::pair<std::string, std::vector<double>>>& extra) {
  const fluid::Grid& g = solver.grid();
  const fluid::Field4& U = solver.state();
  common::H5Writer h5(path);
  std::vector<double> a(std::size_t(g.nx) * std::size_t(g.ny));
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        a[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] = U[k][U.ext.idx(i, j)];
    h5.write(kNames[k], a, {std::size_t(g.ny), std::size_t(g.nx)});
  }
  h5.write_int("state/step", {solver.steps()}, {1});
  h5.write_attr("/", "time", solver.time());
  h5.write_attr("/", "gamma", solver.gas().gamma);
  h5.write_attr("/", "dx", g.dx);
  h5.write_attr("/", "dy", g.dy);
  h5.write_attr("/", "kind", std::string("thinfsi fluid checkpoint"));
  for (const auto& [name, values] : extra)
    h5.write("extra/" + name, values, {values.size()});
  h5.commit();
}

std::vector<std::vector<double>> read_checkpoint(fluid::Solver& solver, const std::string& path,
                                                 const std::vector<std::string>& extra) {
  const common::H5Reader h5(path);
  const fluid::Grid& g = solver.grid();
  auto mismatch = [&](const std::string& what) {
    return std::runtime_error(path + ": checkpoint of another case: " + what +
                              "; resume with the case that wrote it");
  };
  if (h5.read_attr("/", "gamma") != solver.gas().gamma) throw mismatch("gamma differs");
  if (h5.read_attr("/", "dx") != g.dx || h5.read_attr("/", "dy") != g.dy)
    throw mismatch("cell size differs");
  fluid::Field4& U = solver.state();
  for (int k = 0; k < 4; ++k) {
    std::vector<std::size_t> dims;
    const std::vector<double> a = h5.read(kNames[k], &dims);
    if (dims != std::vector<std::size_t>{std::size_t(g.ny), std::size_t(g.nx)})
      throw mismatch("grid size differs");
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        U[k][U.ext.idx(i, j)] = a[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)];
  }
  solver.set_time(h5.read_attr("/", "time"), long(h5.read_int("state/step").at(0)));
  std::vector<std::vector<double>> out;
  for (const std::string& name : extra)
    out.push_back(h5.read("extra/" + name));
  return out;
}

}  // namespace fluid_app
