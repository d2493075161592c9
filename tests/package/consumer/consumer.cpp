// Uses the installed thinfsi libraries: Sod's shock tube with thinfsi::fluid (the exact solution
// and the solver's, docs/method.md section 1) and a cantilever's tip deflection under a small tip
// load with thinfsi::rod (against beam theory, P L^3 / (3 E I)). Prints one line per check and
// exits 1 if a result is off.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fluid/exact_riemann.hpp"
#include "fluid/solver.hpp"
#include "rod/rod.hpp"

namespace {

// Sod: (rho, u, p) = (1, 0, 1) | (0.125, 0, 0.1) at x = 0.5, to t = 0.2 on 200 cells.
bool sod() {
  const thinfsi::fluid::Gas gas;
  const thinfsi::fluid::Primitive left{1.0, 0, 0, 1.0}, right{0.125, 0, 0, 0.1};
  const thinfsi::fluid::ExactRiemann exact(left, right, gas);
  std::printf("sod exact: p* = %.5f, u* = %.5f\n", exact.p_star(), exact.u_star());

  thinfsi::fluid::Grid grid;
  grid.nx = 200, grid.ny = 2, grid.dx = 1.0 / 200, grid.dy = 1.0 / 200;
  thinfsi::fluid::Boundaries bc;  // outflow on every side
  thinfsi::fluid::SolverOptions options;
  options.threads = 1;
  thinfsi::fluid::Solver solver(grid, gas, bc, options);
  solver.set_initial([&](double x, double) { return x < 0.5 ? left : right; });
  const double t_end = 0.2;
  while (solver.time() < t_end * (1 - 1e-14))
    solver.step(std::min(solver.stable_dt(), t_end - solver.time()));
  double l1 = 0;
  for (int i = 0; i < grid.nx; ++i)
    l1 += std::abs(solver.primitive(i, 0).rho - exact.sample((grid.xc(i) - 0.5) / t_end).rho) *
          grid.dx;
  const bool ok = l1 < 5e-3;
  std::printf("sod solver: %ld steps, L1 density error %.2e (%s)\n", solver.steps(), l1,
              ok ? "ok" : "too large");
  return ok;
}

// A unit cantilever, 10 elements, clamped at x = 0, tip load P along y with P L^2 / (E I) = 1e-4:
// small enough for beam theory to hold to about 1e-8.
bool cantilever() {
  thinfsi::rod::RodParams p;
  p.material = {1e9, 1000};
  p.section = {1e-3, 1e-9, 1e-3};  // A, I, thickness
  p.nodes = thinfsi::rod::straight_nodes({0, 0}, {1, 0}, 10);
  p.supports = {{0, true, true, true}};
  thinfsi::rod::Rod rod(p);
  const double EI = p.material.E * p.section.I, P = 1e-4 * EI;
  std::vector<double> f(rod.num_dofs(), 0.0);
  f[3 * 10 + 1] = P;
  rod.set_nodal_forces(f);
  rod.solve_static(1);
  const double ratio = rod.positions()[3 * 10 + 1] / (P / (3 * EI));
  const bool ok = std::abs(ratio - 1) < 1e-4;
  std::printf("rod: tip deflection / (P L^3 / 3 E I) = %.6f (%s)\n", ratio, ok ? "ok" : "off");
  return ok;
}

}  // namespace

int main() {
  const bool a = sod();
  const bool b = cantilever();
  return a && b ? 0 : 1;
}
