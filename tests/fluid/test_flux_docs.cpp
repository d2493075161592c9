// The lists of flux names that users read (docs/case-files.md, the schema's comment in
// proto/fluid_case.proto) are the registry's (fluid/fluxes.hpp), in its order, with the
// solver's default marked.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fluid/fluxes.hpp"
#include "fluid/solver.hpp"

namespace thinfsi::fluid {
namespace {

// The first line of `path` (relative to the source tree) that contains `key`.
std::string line_with(const std::string& path, const std::string& key) {
  std::ifstream in(std::string(THINFSI_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::string line;
  while (std::getline(in, line))
    if (line.find(key) != std::string::npos) return line;
  ADD_FAILURE() << path << " has no line with '" << key << "'";
  return {};
}

// The words between consecutive pairs of `quote`, in order.
std::vector<std::string> between(const std::string& text, char quote) {
  std::vector<std::string> out;
  for (std::size_t a = text.find(quote); a != std::string::npos; a = text.find(quote, a + 1)) {
    const std::size_t b = text.find(quote, a + 1);
    if (b == std::string::npos) break;
    out.push_back(text.substr(a + 1, b - a - 1));
    a = b;
  }
  return out;
}

std::vector<std::string> registry_names() {
  return {Fluxes::names.begin(), Fluxes::names.end()};
}

const std::string kDefault(flux_name(SolverOptions{}.flux));

TEST(FluxDocs, CaseFileTableListsTheRegistry) {
  // | `numerics.flux` | `efm`, `godunov`, ... | `roe` |
  const std::string row = line_with("docs/case-files.md", "| `numerics.flux` |");
  std::vector<std::string> cells;
  std::stringstream in(row);
  for (std::string cell; std::getline(in, cell, '|');)
    cells.push_back(cell);
  ASSERT_GE(cells.size(), 4u) << row;
  EXPECT_EQ(between(cells[2], '`'), registry_names()) << row;
  EXPECT_EQ(between(cells[3], '`'), std::vector<std::string>{kDefault}) << row;
}

TEST(FluxDocs, CaseFileErrorExampleIsTheParsersMessage) {
  const std::string line = line_with("docs/case-files.md", "numerics.flux: unknown");
  try {
    parse_flux_kind("rose");
    FAIL() << "'rose' parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(line.find(e.what()), std::string::npos) << line << "\n  parser: " << e.what();
  }
}

TEST(FluxDocs, SchemaCommentListsTheRegistry) {
  const std::string line = line_with("proto/fluid_case.proto", "string flux = 1;");
  const std::string comment = line.substr(line.find("//"));
  EXPECT_EQ(between(comment, '"'), registry_names()) << line;
  EXPECT_NE(comment.find('"' + kDefault + "\" (default)"), std::string::npos) << line;
}

}  // namespace
}  // namespace thinfsi::fluid