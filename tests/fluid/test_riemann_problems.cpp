// Shock-tube problems on the 2D solver against the exact solution (exact_riemann.hpp): Sod (Toro's
// chapter-4 test 1 at t = 0.25) and Toro's tests 1-5 (Toro, Riemann Solvers, 3rd ed., Table 6.2,
// with its x0 and output times), each run along x (N x 4 cells) and along y (4 x N cells) with
// outflow boundaries, for every flux at N = 100, 200, 400 on [0, 1], CFL 0.5 (sum form).
// Checked: the L1 error of density at N = 400 is under a bound (the measured value plus about
// 20 %), the error decreases with N, and the runs along x and along y agree bit for bit (both are
// stepped with the same dt, the smaller of the two stable_dt(); whether those agree is printed).
// The error is measured against the exact cell averages (64-point midpoint rule per cell); the
// error against the exact value at the cell centre is printed too, but it is not monotone in N:
// a discontinuity that falls inside a cell contributes jump x distance to the centre, which
// depends on where the wave lands relative to the grid (Toro5 at N = 200 is the clear case).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "fluid/exact_riemann.hpp"
#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

const Gas kAir{1.4};

struct ShockTube {
  const char* name;
  Primitive left, right;
  double x0, t_end;
  // L1(rho) at N = 400 per flux, in the order of kBoundColumns: the measured value + ~20 %
  double bound[4];
};

// The fluxes the bounds were measured for. A flux of the registry not listed here must do at
// least as well as the worst of them (the largest bound of the tube).
constexpr std::string_view kBoundColumns[] = {"efm", "godunov", "roe", "hllc"};

const ShockTube kTubes[] = {
    {"Sod",
     {1.0, 0.0, 0.0, 1.0},
     {0.125, 0.0, 0.0, 0.1},
     0.5,
     0.25,
     {1.9e-3, 1.7e-3, 1.7e-3, 1.8e-3}},
    {"Toro1",
     {1.0, 0.75, 0.0, 1.0},
     {0.125, 0.0, 0.0, 0.1},
     0.3,
     0.2,
     {2.5e-3, 2.1e-3, 2.1e-3, 2.2e-3}},
    {"Toro2",
     {1.0, -2.0, 0.0, 0.4},
     {1.0, 2.0, 0.0, 0.4},
     0.5,
     0.15,
     // Roe measured 2.34e-3 with the positivity fallback of muscl.hpp as committed
     {2.5e-3, 2.5e-3, 2.8e-3, 1.9e-3}},
    {"Toro3",
     {1.0, 0.0, 0.0, 1000.0},
     {1.0, 0.0, 0.0, 0.01},
     0.5,
     0.012,
     {4.8e-2, 4.8e-2, 4.8e-2, 4.8e-2}},
    {"Toro4",
     {5.99924, 19.5975, 0.0, 460.894},
     {5.99242, -6.19633, 0.0, 46.0950},
     0.4,
     0.035,
     {1.45e-1, 1.5e-1, 1.5e-1, 1.5e-1}},
    {"Toro5",
     {1.0, -19.59745, 0.0, 1000.0},
     {1.0, -19.59745, 0.0, 0.01},
     0.8,
     0.012,
     {3.4e-2, 9.4e-3, 1.2e-2, 9.2e-3}},
};

Boundaries outflow() {
  const SideBc s{BcKind::kOutflow, {}};
  return {s, s, s, s};
}

struct TubeResult {
  double l1 = 0;           // L1 error of density along the tube, against exact cell averages
  double l1_point = 0;     // the same against the exact density at the cell centres
  bool bitwise_xy = true;  // the y run is the transposed x run, bit for bit
  bool same_dt = true;     // stable_dt() agreed bit for bit at every step
  bool rows_equal = true;  // every row (column) across the tube is the same, bit for bit
  long steps = 0;
};

TubeResult run_tube(const ShockTube& tube, FluxKind flux, int n) {
  constexpr int kAcross = 4, kSub = 64;
  const double h = 1.0 / n;
  const SolverOptions opt{flux, 0.5, CflForm::kSum, 1};
  Solver sx(Grid{n, kAcross, 0.0, 0.0, h, h}, kAir, outflow(), opt);
  Solver sy(Grid{kAcross, n, 0.0, 0.0, h, h}, kAir, outflow(), opt);
  sx.set_initial([&](double x, double) { return x < tube.x0 ? tube.left : tube.right; });
  sy.set_initial([&](double, double y) { return swap_uv(y < tube.x0 ? tube.left : tube.right); });
  TubeResult res;
  while (sx.time() < tube.t_end) {
    const double dx = sx.stable_dt(), dy = sy.stable_dt();
    res.same_dt = res.same_dt && dx == dy;
    const double dt = std::min({dx, dy, tube.t_end - sx.time()});
    sx.step(dt), sy.step(dt);
    if (tube.t_end - sx.time() < 1e-14 * tube.t_end) break;
  }
  res.steps = sx.steps();
  const ExactRiemann exact(tube.left, tube.right, kAir);
  const double t = sx.time();
  for (int i = 0; i < n; ++i) {
    const Primitive w = sx.primitive(i, 0);
    const double xc = sx.grid().xc(i);
    res.l1_point += std::abs(w.rho - exact.sample((xc - tube.x0) / t).rho) * h;
    double mean = 0;  // cell average of the exact density, midpoint rule on kSub sub-cells
    for (int k = 0; k < kSub; ++k) {
      const double x = xc + h * ((k + 0.5) / kSub - 0.5);
      mean += exact.sample((x - tube.x0) / t).rho / kSub;
    }
    res.l1 += std::abs(w.rho - mean) * h;
    for (int j = 0; j < kAcross; ++j) {
      const Primitive a = sx.primitive(i, j), b = sy.primitive(j, i);
      res.bitwise_xy = res.bitwise_xy && a.rho == b.rho && a.u == b.v && a.v == b.u && a.p == b.p;
      const Primitive a0 = sx.primitive(i, 0);
      res.rows_equal =
          res.rows_equal && a.rho == a0.rho && a.u == a0.u && a.v == a0.v && a.p == a0.p;
    }
  }
  return res;
}

class ShockTubes : public ::testing::TestWithParam<std::tuple<int, FluxKind>> {};

TEST_P(ShockTubes, ConvergeToTheExactSolutionAlongXAndAlongY) {
  const ShockTube& tube = kTubes[std::get<0>(GetParam())];
  const FluxKind flux = std::get<1>(GetParam());
  const int sizes[] = {100, 200, 400};
  double l1[3];
  for (int k = 0; k < 3; ++k) {
    TubeResult r;
    try {
      r = run_tube(tube, flux, sizes[k]);
    } catch (const NonPhysicalState& e) {
      // Seen on Toro2 (p* = 0.0019) when the limited MUSCL slopes extrapolate p or rho to a
      // negative face value next to the centre: the reconstruction needs a positivity fallback.
      FAIL() << "N = " << sizes[k] << ": " << e.what();
    }
    l1[k] = r.l1;
    std::printf(
        "[ tube ] %-5s %-7s N=%3d  L1(rho) = %.4e (cell centres %.4e)  steps %4ld  "
        "xy-bitwise %d  dt-equal %d\n",
        tube.name, std::string(flux_name(flux)).c_str(), sizes[k], r.l1, r.l1_point, r.steps,
        int(r.bitwise_xy), int(r.same_dt));
    EXPECT_TRUE(r.bitwise_xy) << "N = " << sizes[k];
    EXPECT_TRUE(r.rows_equal) << "N = " << sizes[k];
  }
  EXPECT_LT(l1[1], l1[0]);
  EXPECT_LT(l1[2], l1[1]);
  double bound = *std::max_element(std::begin(tube.bound), std::end(tube.bound));
  for (std::size_t c = 0; c < std::size(kBoundColumns); ++c)
    if (kBoundColumns[c] == flux_name(flux)) bound = tube.bound[c];
  EXPECT_LT(l1[2], bound);
}

INSTANTIATE_TEST_SUITE_P(AllTubes, ShockTubes,
                         ::testing::Combine(::testing::Range(0, int(std::size(kTubes))),
                                            ::testing::ValuesIn(kAllFluxKinds)),
                         [](const ::testing::TestParamInfo<std::tuple<int, FluxKind>>& p) {
                           return std::string(kTubes[std::get<0>(p.param)].name) + "_" +
                                  std::string(flux_name(std::get<1>(p.param)));
                         });

}  // namespace
}  // namespace thinfsi::fluid