#include "checkpoint.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "common/h5.hpp"

namespace thinfsi::fluid_app {
namespace {
const char* kNames[4] = {"state/rho", "state/rho_u", "state/rho_v", "state/rho_E"};

// FNV-1a, 64 bits, over the bytes of the doubles of every array in order: a checksum of the
// checkpoint's numbers, kept in the file and checked when it is read back.
struct Checksum {
  std::uint64_t h = 14695981039346656037ull;
  void add(const std::vector<double>& v) {
    for (double x : v) {
      unsigned char b[sizeof x];
      std::memcpy(b, &x, sizeof x);
      for (unsigned char c : b)
        h = (h ^ c) * 1099511628211ull;
    }
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

}  // namespace

namespace {

// The file of write_checkpoint; variable(k) gives variable k of every interior cell, row-major.
template <class Variable>
void write_file(const thinfsi::fluid::Grid& g, const thinfsi::fluid::Gas& gas, double time,
                long steps, const std::string& path,
                const std::vector<std::pair<std::string, std::vector<double>>>& extra,
                Variable variable) {
  std::size_t bytes = 4 * 8 * std::size_t(g.nx) * std::size_t(g.ny) + 8;
  for (const auto& x : extra)
    bytes += 8 * x.second.size();
  thinfsi::common::H5Writer h5(path, bytes);  // the space reserved, each variable written in turn
  Checksum sum;
  for (int k = 0; k < 4; ++k) {
    const std::vector<double>& a = variable(k);
    h5.write(kNames[k], a, {std::size_t(g.ny), std::size_t(g.nx)});
    sum.add(a);
  }
  h5.write_int("state/step", {steps}, {1});
  h5.write_attr("/", "time", time);
  h5.write_attr("/", "gamma", gas.gamma);
  h5.write_attr("/", "dx", g.dx);
  h5.write_attr("/", "dy", g.dy);
  h5.write_attr("/", "kind", std::string("thinfsi fluid checkpoint"));
  for (const auto& [name, values] : extra) {
    h5.write("extra/" + name, values, {values.size()});
    sum.add(values);
  }
  sum.add({time, double(steps)});
  h5.write_attr("/", "checksum", sum.hex());
  h5.commit();
}

}  // namespace

void write_checkpoint(const thinfsi::fluid::Solver& solver, const std::string& path,
                      const std::vector<std::pair<std::string, std::vector<double>>>& extra) {
  const thinfsi::fluid::Grid& g = solver.grid();
  const thinfsi::fluid::Field4& U = solver.state();
  std::vector<double> a(std::size_t(g.nx) * std::size_t(g.ny));
  write_file(g, solver.gas(), solver.time(), solver.steps(), path, extra,
             [&](int k) -> const std::vector<double>& {
               for (int j = 0; j < g.ny; ++j)
                 for (int i = 0; i < g.nx; ++i)
                   a[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] = U[k][U.ext.idx(i, j)];
               return a;
             });
}

void write_checkpoint(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Gas& gas, double time,
                      long steps, const std::function<std::vector<double>(int k)>& variable,
                      const std::string& path,
                      const std::vector<std::pair<std::string, std::vector<double>>>& extra) {
  const std::size_t n = std::size_t(grid.nx) * std::size_t(grid.ny);
  std::vector<double> a;
  write_file(grid, gas, time, steps, path, extra, [&](int k) -> const std::vector<double>& {
    std::vector<double>().swap(a);  // the last variable's cells go before the next one comes
    a = variable(k);
    if (a.size() != n)
      throw std::invalid_argument("write_checkpoint: variable " + std::to_string(k) + " of " +
                                  std::to_string(a.size()) + " cells for a grid of " +
                                  std::to_string(n));
    return a;
  });
}

// Everything is read and checked before the solver is touched: a checkpoint that cannot be used
// leaves the solver as it was.
std::vector<std::vector<double>> read_checkpoint(const thinfsi::fluid::Grid& g,
                                                 const thinfsi::fluid::Gas& gas,
                                                 const std::string& path,
                                                 const std::vector<std::string>& extra,
                                                 WholeState& whole) {
  const thinfsi::common::H5Reader h5(path);
  auto mismatch = [&](const std::string& what) {
    return std::runtime_error(path + ": checkpoint of another case: " + what +
                              "; resume with the case that wrote it");
  };
  if (h5.read_attr("/", "gamma") != gas.gamma) throw mismatch("gamma differs");
  if (h5.read_attr("/", "dx") != g.dx || h5.read_attr("/", "dy") != g.dy)
    throw mismatch("cell size differs");
  Checksum sum;
  std::array<std::vector<double>, 4> state;
  for (std::size_t k = 0; k < 4; ++k) {
    std::vector<std::size_t> dims;
    state[k] = h5.read(kNames[k], &dims);
    if (dims != std::vector<std::size_t>{std::size_t(g.ny), std::size_t(g.nx)} ||
        state[k].size() != std::size_t(g.nx) * std::size_t(g.ny))
      throw mismatch("grid size differs");
    sum.add(state[k]);
  }
  const double time = h5.read_attr("/", "time");
  const std::vector<long long> step = h5.read_int("state/step");
  if (step.size() != 1)
    throw std::runtime_error(path + ": state/step holds " + std::to_string(step.size()) +
                             " numbers, not 1; the checkpoint is damaged");
  std::vector<std::vector<double>> out;
  for (const std::string& name : extra) {
    out.push_back(h5.read("extra/" + name));
    sum.add(out.back());
  }
  sum.add({time, double(step[0])});
  if (h5.exists_attr("/", "checksum") && h5.read_attr_string("/", "checksum") != sum.hex())
    throw std::runtime_error(path + ": the numbers' checksum is " + sum.hex() + ", but " +
                             h5.read_attr_string("/", "checksum") +
                             " was stored when the checkpoint was written; the file is damaged");
  whole.U = std::move(state);
  whole.time = time, whole.steps = long(step[0]);
  return out;
}

std::vector<std::vector<double>> read_checkpoint(thinfsi::fluid::Solver& solver,
                                                 const std::string& path,
                                                 const std::vector<std::string>& extra) {
  const thinfsi::fluid::Grid& g = solver.grid();
  WholeState state;
  std::vector<std::vector<double>> out = read_checkpoint(g, solver.gas(), path, extra, state);
  thinfsi::fluid::Field4& U = solver.state();
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        U[k][U.ext.idx(i, j)] =
            state.U[std::size_t(k)][std::size_t(j) * std::size_t(g.nx) + std::size_t(i)];
  solver.set_time(state.time, state.steps);
  return out;
}

std::vector<double> checkpoint_extra(const std::string& path, const std::string& name) {
  const thinfsi::common::H5Reader h5(path);
  if (!h5.exists("extra/" + name)) return {};
  return h5.read("extra/" + name);
}

}  // namespace thinfsi::fluid_app
