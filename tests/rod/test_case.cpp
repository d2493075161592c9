// The structure case file: a valid case converts to the library's values; bad values are refused
// with the origin, the key, the value and the fix.
#ifdef THINFSI_ROD_APP
#include <gtest/gtest.h>

#include <string>

#include "common/case_file.hpp"
#include "rod_case.hpp"

namespace {

const char* kCase = R"(
name: "t"
material { youngs_modulus: 6.0e9 density: 1000 }
section { area: 1.0e-3 inertia: 2.25e-9 thickness: 3.0e-3 }
geometry { straight { start { x: 0 y: -0.5 } end { x: 0 y: 0.5 } n_elements: 50 } }
supports { node: 0 x: true }
supports { node: -1 x: true }
newmark { beta: 0.5 gamma: 1.0 dt: 8.0e-6 end_time: 0.01 }
load { pressure_difference: -405300 }
output { path: "out.h5" interval: 25 }
)";

std::string error_of(const std::vector<std::string>& overrides, const std::string& text = kCase) {
  try {
    rod_app::parse_rod_case(text, "case.textproto", overrides);
  } catch (const common::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(RodCase, ValidCaseConverts) {
  const rod_app::RodSetup s = rod_app::parse_rod_case(kCase, "case.textproto");
  EXPECT_EQ(s.params.nodes.size(), 51u);
  ASSERT_EQ(s.params.supports.size(), 2u);
  EXPECT_EQ(s.params.supports[1].node, 50);
  EXPECT_TRUE(s.params.supports[1].x);
  EXPECT_FALSE(s.params.supports[1].y);
  EXPECT_EQ(s.params.newmark.beta, 0.5);
  EXPECT_EQ(s.params.newmark.tol, 1e-10);  // 0 means the default
  EXPECT_EQ(s.params.newmark.max_iter, 25);
  EXPECT_EQ(s.params.quadrature_points_per_element, 2);
  EXPECT_EQ(s.load.pressure_difference, -405300);
  EXPECT_EQ(s.output_interval, 25);
}

TEST(RodCase, BadValuesNameKeyValueAndFix) {
  struct Bad {
    std::string override_, expected;
  };
  const Bad bad[] = {
      {"material.youngs_modulus=-1", "case.textproto: material.youngs_modulus = -1: must be > 0"},
      {"geometry.straight.n_elements=0", "geometry.straight.n_elements = 0: must be >= 1"},
      {"newmark.beta=0", "newmark.beta = 0: must lie in (0, 0.5]"},
      {"newmark.gamma=0.3", "newmark.gamma = 0.3: must lie in [0.5, 1.5]"},
      {"newmark.beta=0.3", "newmark.beta = 0.3: must be >= gamma/2 = 0.5"},
      {"newmark.dt=0", "newmark.dt = 0: must be > 0"},
      {"output.interval=0", "output.interval = 0: must be >= 1"},
      {"quadrature_points_per_element=7", "quadrature_points_per_element = 7: must lie in 1 .. 4"},
  };
  for (const Bad& b : bad) {
    const std::string m = error_of({b.override_});
    EXPECT_NE(m.find(b.expected), std::string::npos) << b.override_ << " -> " << m;
  }
  const std::string text(kCase);
  EXPECT_NE(error_of({}, text + "supports { node: 99 x: true }")
                .find("supports[2].node = 99: must name a node: 0 .. 50"),
            std::string::npos);
  EXPECT_NE(error_of({}, text + "supports { node: 3 }").find("supports[2] = (nothing restrained)"),
            std::string::npos);
  const size_t g0 = text.find("geometry"), g1 = text.find('\n', g0);
  EXPECT_NE(error_of({}, text.substr(0, g0) + text.substr(g1)).find("geometry = (unset)"),
            std::string::npos);
}

}  // namespace
#endif
