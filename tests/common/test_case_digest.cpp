// The case digest: FNV-1a's published values, the same digest for the merged case and for its
// text written out and read back, another digest for any changed value.
#include <gtest/gtest.h>

#include <regex>

#include "common/case_digest.hpp"
#include "common/case_file.hpp"
#include "coupled_case.pb.h"

namespace {

// A coupled case with values whose text form must keep every bit (1/1.4 has no short decimal).
constexpr const char* kCase = R"(
name: "digest"
gas { gamma: 1.4 }
grid { nx: 85 ny: 100 origin { x: 0 y: -1 } lx: 1.7 ly: 2.0 }
boundaries { left { kind: INFLOW state { rho: 1 u: 1.8 v: 0 p: 0.714285714285714285 } } }
structure {
  solver: "rod"
  material { youngs_modulus: 6.0e9 density: 1000 }
  geometry { straight { start { x: 2.0 y: 4.3 } end { x: 2.0 y: 5.3 } n_elements: 50 } }
  supports { node: 0 x: true }
  supports { node: -1 x: true }
}
end_time: 0.0025
)";

thinfsi::CoupledCase parsed(const std::string& text) {
  thinfsi::CoupledCase c;
  thinfsi::common::parse_text_proto(text, "digest.textproto", c);
  return c;
}

TEST(CaseDigest, FnvOneAHasItsPublishedValues) {
  EXPECT_EQ(thinfsi::common::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(thinfsi::common::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(thinfsi::common::fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(CaseDigest, IsNamedAndSixteenHexDigits) {
  const std::string d = thinfsi::common::case_digest(parsed(kCase));
  EXPECT_TRUE(std::regex_match(d, std::regex("fnv1a64:[0-9a-f]{16}"))) << d;
}

TEST(CaseDigest, TheMergedCaseWrittenAndReadBackHasTheSameDigest) {
  thinfsi::CoupledCase c = parsed(kCase);
  thinfsi::common::apply_override(c, "numerics.cfl=0.3");
  thinfsi::common::apply_override(c, "hold.max_time=0.002");
  const thinfsi::CoupledCase back = parsed(thinfsi::common::to_text(c));
  EXPECT_EQ(thinfsi::common::case_digest(back), thinfsi::common::case_digest(c))
      << thinfsi::common::to_text(c);
  EXPECT_EQ(back.boundaries().left().state().p(), c.boundaries().left().state().p());
}

TEST(CaseDigest, AnyChangedValueChangesIt) {
  const thinfsi::CoupledCase c = parsed(kCase);
  const std::string d = thinfsi::common::case_digest(c);
  EXPECT_EQ(thinfsi::common::case_digest(parsed(kCase)), d);  // the same text twice
  for (const char* set : {"numerics.cfl=0.4", "end_time=0.0026", "structure.solver=rigid",
                          "grid.nx=86", "gas.gamma=1.4000000000000001"}) {
    thinfsi::CoupledCase changed = c;
    thinfsi::common::apply_override(changed, set);
    EXPECT_NE(thinfsi::common::case_digest(changed), d) << set;
  }
}

}  // namespace
