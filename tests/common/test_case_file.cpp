// Case files: errors name the file, the line, the column and the key.
#include <gtest/gtest.h>

#include "common/case_file.hpp"
#include "fluid_case.pb.h"

namespace {

std::string error_of(const std::string& text) {
  thinfsi::FluidCase c;
  try {
    thinfsi::common::parse_text_proto(text, "case.textproto", c);
  } catch (const thinfsi::common::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseFile, ParsesAValidCase) {
  thinfsi::FluidCase c;
  thinfsi::common::parse_text_proto("name: 'sod' grid { nx: 100 ny: 4 lx: 1 ly: 0.04 }", "x", c);
  EXPECT_EQ(c.name(), "sod");
  EXPECT_EQ(c.grid().nx(), 100);
  EXPECT_DOUBLE_EQ(c.grid().ly(), 0.04);
}

TEST(CaseFile, AnUnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of("name: 'a'\ngrid { nx: 10 nz: 3 }\n");
  EXPECT_NE(e.find("case.textproto:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("nz"), std::string::npos) << e;
}

TEST(CaseFile, AWrongTypeIsRefused) {
  const std::string e = error_of("grid { nx: 'ten' }");
  EXPECT_NE(e.find("case.textproto:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("nx"), std::string::npos) << e;
}

TEST(CaseFile, AMissingFileIsNamed) {
  thinfsi::FluidCase c;
  try {
    thinfsi::common::load_text_proto("/nonexistent/case.textproto", c);
    FAIL();
  } catch (const thinfsi::common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/case.textproto"), std::string::npos);
  }
}

TEST(CaseFile, OverridesSetNestedKeysAndStrings) {
  thinfsi::FluidCase c;
  thinfsi::common::parse_text_proto("grid { nx: 10 ny: 5 } numerics { flux: 'roe' }", "x", c);
  thinfsi::common::apply_override(c, "grid.nx=200");
  thinfsi::common::apply_override(c, "numerics.flux=hllc");
  thinfsi::common::apply_override(c, "stop.end_time=0.25");
  EXPECT_EQ(c.grid().nx(), 200);
  EXPECT_EQ(c.grid().ny(), 5);
  EXPECT_EQ(c.numerics().flux(), "hllc");
  EXPECT_DOUBLE_EQ(c.stop().end_time(), 0.25);
}

TEST(CaseFile, ABadOverrideNamesTheKeyAndTheFieldsThatExist) {
  thinfsi::FluidCase c;
  try {
    thinfsi::common::apply_override(c, "grid.nz=3");
    FAIL();
  } catch (const thinfsi::common::CaseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'nz' is not a field of GridSpec"), std::string::npos) << m;
    EXPECT_NE(m.find("nx, ny"), std::string::npos) << m;
  }
  EXPECT_THROW(thinfsi::common::apply_override(c, "grid.nx=abc"), thinfsi::common::CaseError);
  EXPECT_THROW(thinfsi::common::apply_override(c, "gridnx"), thinfsi::common::CaseError);
}

}  // namespace
