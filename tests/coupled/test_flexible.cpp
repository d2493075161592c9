// The paper's flexible case (docs/method.md 4.2) in short, through the launcher and the real
// services: cases/flexible_short.textproto, 130 x 240 cells, 2 ms held, 2.5 ms after the release.
// The rod must move downstream in one piece, with finite flow and structure, and its energy must
// do what the Newmark parameters say: gamma = 1 dissipates (the work done by the flow exceeds the
// kinetic plus strain energy by a part that never decreases), the trapezoidal rule keeps the
// balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/h5.hpp"
#include "launch.hpp"

namespace {

using namespace thinfsi::testing;

struct ShortRun {
  std::vector<double> phase, time, deflection, fx, kinetic, strain, work;
  int outputs = 0;
};

ShortRun run_short(const std::string& name, const std::string& newmark) {
  const fs::path dir = scratch(name);
  const Result r = launch(kRoot + "/cases/flexible_short.textproto --quiet --no-plots " + newmark +
                              " --out " + dir.string(),
                          dir);
  EXPECT_EQ(r.status, 0) << r.output;
  ShortRun run;
  const thinfsi::common::H5Reader h((dir / "history.h5").string());
  run.phase = h.read("history/phase");
  run.time = h.read("history/time");
  run.deflection = h.read("history/deflection_x");
  run.fx = h.read("history/fx");
  run.kinetic = h.read("history/kinetic");
  run.strain = h.read("history/strain");
  run.work = h.read("history/external_work");
  // Every history column finite (the limits dt_b and dt_structure are infinite for a rod at rest)
  for (const char* column : {"dt", "dt_fluid", "residual", "fx", "fy", "kinetic", "strain",
                             "external_work", "deflection_x", "deflection_y", "mass", "energy"}) {
    const std::vector<double> v = h.read(std::string("history/") + column);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
        << column;
  }
  // The rod in one piece at every output: finite, every element within 5 % of its length 2 cm and
  // no turn of more than 60 degrees between neighbours; the last snapshot of the flow finite with
  // positive density and pressure.
  for (int k = 0;; ++k) {
    char file[32];
    std::snprintf(file, sizeof file, "out_%05d.structure.h5", k);
    if (!fs::exists(dir / file)) break;
    ++run.outputs;
    std::vector<std::size_t> dims;
    const std::vector<double> x =
        thinfsi::common::H5Reader((dir / file).string()).read("rod/positions", &dims);
    EXPECT_EQ(dims, (std::vector<std::size_t>{51, 2})) << file;
    if (dims.size() != 2 || dims[0] < 2) continue;
    double previous_angle = 0;
    for (std::size_t e = 0; e + 1 < dims[0]; ++e) {
      const double dx = x[2 * e + 2] - x[2 * e], dy = x[2 * e + 3] - x[2 * e + 1];
      EXPECT_NEAR(std::hypot(dx, dy), 0.02, 0.001) << file << " element " << e;
      const double angle = std::atan2(dy, dx);
      if (e > 0) {
        EXPECT_LT(std::abs(std::remainder(angle - previous_angle, 2 * M_PI)), M_PI / 3)
            << file << " element " << e;
      }
      previous_angle = angle;
    }
  }
  char last[32];
  std::snprintf(last, sizeof last, "fields_%06d.h5", run.outputs - 1);
  const thinfsi::common::H5Reader fields((dir / last).string());
  for (const char* f : {"fields/rho", "fields/p"}) {
    const std::vector<double> v = fields.read(f);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && x > 0; }))
        << last << " " << f;
  }
  return run;
}

// kinetic + strain - work of the flow over the coupled steps: minus what the scheme dissipated.
std::vector<double> dissipated(const ShortRun& r) {
  std::vector<double> d;
  for (std::size_t k = 0; k < r.phase.size(); ++k)
    if (r.phase[k] == 1.0) d.push_back(r.work[k] - r.kinetic[k] - r.strain[k]);
  return d;
}

TEST(Flexible, TheShortCaseMovesDownstreamInOnePieceAndGammaOneDissipates) {
  const ShortRun r = run_short("flexible_gamma1", "");
  ASSERT_GE(r.outputs, 6);  // the release and every 0.5 ms to 2.5 ms
  ASSERT_EQ(r.phase.back(), 1.0);
  // Downstream (+x): the middle has moved by more than 20 cm at 2.5 ms (44 cm on this grid when
  // this was written), pushed by a positive drag at every coupled step.
  EXPECT_GT(r.deflection.back(), 0.20);
  for (std::size_t k = 0; k < r.phase.size(); ++k)
    if (r.phase[k] == 1.0) {
      EXPECT_GT(r.fx[k], 0.0) << "step " << k;
    }
  const std::vector<double> d = dissipated(r);
  const double w = *std::max_element(r.work.begin(), r.work.end());
  ASSERT_GT(w, 0.0);
  for (std::size_t k = 1; k < d.size(); ++k)
    ASSERT_GE(d[k] - d[k - 1], -1e-12 * w) << "the dissipated energy decreased at step " << k;
  EXPECT_GT(d.back(), 1e-2 * w);  // and the scheme does dissipate (6.9 % of the work here)
}

TEST(Flexible, TheShortCaseWithTheTrapezoidalRuleKeepsTheEnergyBalance) {
  const ShortRun r =
      run_short("flexible_trapezoidal",
                "--set structure.newmark.beta=0.25 --set structure.newmark.gamma=0.5");
  const std::vector<double> d = dissipated(r);
  const double w = *std::max_element(r.work.begin(), r.work.end());
  ASSERT_GT(w, 0.0);
  const double worst = std::abs(*std::max_element(
      d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }));
  // 7.7e-4 of the work when this was written: the trapezoidal rule is exact for a linear rod,
  // here the log-strain membrane and the large rotations leave an O(dt^3) error per step.
  EXPECT_LT(worst, 1e-3 * w) << "the trapezoidal rule should neither make nor lose energy";
}

}  // namespace
