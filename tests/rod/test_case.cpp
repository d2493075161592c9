// The structure case file: a valid case converts to the library's values; bad values are refused
// with the origin, the key, the value and the fix.
#ifdef THINFSI_ROD_APP
#include <gtest/gtest.h>

#include <string>

#include "common/case_file.hpp"
#include "coupled_case.pb.h"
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
    thinfsi::rod_app::parse_rod_case(text, "case.textproto", overrides);
  } catch (const thinfsi::common::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(RodCase, ValidCaseConverts) {
  const thinfsi::rod_app::RodSetup s = thinfsi::rod_app::parse_rod_case(kCase, "case.textproto");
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

// The structure of a coupled case carries the same messages; it converts to the same parameters
// (no time step or output needed there) and is refused with its keys under "structure.".
const char* kCoupledStructure = R"(
structure {
  material { youngs_modulus: 6.0e9 density: 1000 }
  section { area: 1.0e-3 inertia: 2.25e-9 thickness: 3.0e-3 }
  geometry { straight { start { x: 0 y: -0.5 } end { x: 0 y: 0.5 } n_elements: 50 } }
  supports { node: 0 x: true }
  supports { node: -1 x: true }
  newmark { beta: 0.5 gamma: 1.0 }
}
)";

thinfsi::CoupledCase coupled(const std::vector<std::string>& overrides = {}) {
  thinfsi::CoupledCase c;
  thinfsi::common::parse_text_proto(kCoupledStructure, "coupled.textproto", c);
  for (const std::string& o : overrides)
    thinfsi::common::apply_override(c, o);
  return c;
}

TEST(RodCase, CoupledStructureConvertsLikeTheStandaloneCase) {
  const thinfsi::rod::RodParams a =
      thinfsi::rod_app::parse_rod_case(kCase, "case.textproto").params;
  const thinfsi::rod::RodParams b = thinfsi::rod_app::rod_params_of(coupled(), "coupled.textproto");
  ASSERT_EQ(b.nodes.size(), a.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(b.nodes[i].x, a.nodes[i].x);
    EXPECT_EQ(b.nodes[i].y, a.nodes[i].y);
  }
  ASSERT_EQ(b.supports.size(), a.supports.size());
  for (std::size_t i = 0; i < a.supports.size(); ++i) {
    EXPECT_EQ(b.supports[i].node, a.supports[i].node);
    EXPECT_EQ(b.supports[i].x, a.supports[i].x);
    EXPECT_EQ(b.supports[i].y, a.supports[i].y);
    EXPECT_EQ(b.supports[i].theta, a.supports[i].theta);
  }
  EXPECT_EQ(b.material.E, a.material.E);
  EXPECT_EQ(b.material.rho, a.material.rho);
  EXPECT_EQ(b.section.A, a.section.A);
  EXPECT_EQ(b.section.I, a.section.I);
  EXPECT_EQ(b.section.thickness, a.section.thickness);
  EXPECT_EQ(b.newmark.beta, a.newmark.beta);
  EXPECT_EQ(b.newmark.gamma, a.newmark.gamma);
  EXPECT_EQ(b.newmark.tol, a.newmark.tol);
  EXPECT_EQ(b.newmark.max_iter, a.newmark.max_iter);
  EXPECT_EQ(b.quadrature_points_per_element, a.quadrature_points_per_element);
}

TEST(RodCase, CoupledStructureErrorsNameTheCoupledKey) {
  try {
    thinfsi::rod_app::rod_params_of(coupled({"structure.material.density=0"}), "coupled.textproto");
    FAIL() << "density 0 accepted";
  } catch (const thinfsi::common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "coupled.textproto: structure.material.density = 0: must be > 0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(thinfsi::rod_app::rod_params_of(coupled({"structure.newmark.beta=0.3"}), "c"),
               thinfsi::common::CaseError);  // beta < gamma / 2
}

}  // namespace
#endif
