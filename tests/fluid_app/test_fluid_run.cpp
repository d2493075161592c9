// fluid_run end to end: the files it writes, its errors, and that a refused case destroys
// nothing that was there.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/h5.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& args) {
  // One log per test: CTest runs the tests of this file side by side.
  const std::string log =
      (fs::temp_directory_path() /
       ("thinfsi_fluid_run_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".log"))
          .string();
  const int rc = std::system((std::string(FLUID_RUN) + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FluidRun, WritesSnapshotsXdmfCaseAndSummary) {
  const fs::path out = fs::temp_directory_path() / "thinfsi_run_sod";
  fs::remove_all(out);
  const Result r = run(std::string(CASES_DIR) +
                       "/sod_x.textproto --quiet --set grid.nx=200 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  // interval 0.05 up to 0.2: the initial state and four more
  for (int k = 0; k < 5; ++k) {
    const fs::path f = out / ("fields_00000" + std::to_string(k) + ".h5");
    ASSERT_TRUE(fs::exists(f)) << f;
    thinfsi::common::H5Reader h5(f.string());
    std::vector<std::size_t> dims;
    h5.read("fields/rho", &dims);
    EXPECT_EQ(dims, (std::vector<std::size_t>{4, 200}));
    EXPECT_EQ(h5.read("grid/x").size(), 201u);
    EXPECT_NEAR(h5.read_attr("/", "time"), 0.05 * k, 1e-12);
  }
  EXPECT_FALSE(fs::exists(out / "fields_000005.h5"));
  const std::string xmf = read(out / "fields.xmf");
  EXPECT_NE(xmf.find("fields_000004.h5:/fields/p"), std::string::npos);
  EXPECT_NE(xmf.find("<Time Value=\"0.20000000000000001\"/>"), std::string::npos) << xmf;
  EXPECT_NE(read(out / "case.textproto").find("nx: 200"), std::string::npos);
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"ended_by\": \"end_time\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"riemann_l1_density_error\""), std::string::npos) << summary;
  fs::remove_all(out);
}

TEST(FluidRun, ARefusedCaseNamesTheKeyExitsTwoAndKeepsEarlierResults) {
  const fs::path out = fs::temp_directory_path() / "thinfsi_run_keep";
  fs::remove_all(out);
  ASSERT_EQ(run(std::string(CASES_DIR) + "/sod_x.textproto --quiet --set grid.nx=50 --out " +
                out.string())
                .status,
            0);
  const std::string before = read(out / "summary.json");
  const Result r =
      run(std::string(CASES_DIR) + "/sod_x.textproto --set numerics.cfl=2 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("numerics.cfl: must be in (0, 1] (got 2)"), std::string::npos)
      << r.output;
  EXPECT_EQ(read(out / "summary.json"), before);
  fs::remove_all(out);
}

TEST(FluidRun, AnUnknownOptionOrMissingCaseIsAUsageError) {
  EXPECT_EQ(run("--bogus").status, 2);
  const Result r = run("/nonexistent.textproto");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent.textproto: cannot open"), std::string::npos) << r.output;
}

// The same data with Roe's flux, whose HLLE fallback keeps the centre physical: the run ends,
// and its error is measured against the exact solution with the vacuum in it (before, the exact
// solver refused such data after the run, exit 2).
TEST(FluidRun, ARarefactionIntoVacuumRunsWithRoeAndIsMeasuredAgainstTheVacuum) {
  const fs::path out = fs::temp_directory_path() / "thinfsi_run_vacuum";
  fs::remove_all(out);
  const Result r = run(std::string(CASES_DIR) +
                       "/sod_x.textproto --set numerics.cfl=0.9 --set numerics.flux=roe "
                       "--set 'initial.riemann.left={rho: 1 u: -10 p: 0.01}' "
                       "--set 'initial.riemann.right={rho: 1 u: 10 p: 0.01}' --out " +
                       out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  const std::string key = "L1 density error against the exact Riemann solution: ";
  const std::size_t at = r.output.find(key);
  ASSERT_NE(at, std::string::npos) << r.output;
  const double l1 = std::stod(r.output.substr(at + key.size()));
  EXPECT_LT(l1, 1e-2) << r.output;  // 4.5e-4 measured; against the initial states it is O(1)
  fs::remove_all(out);
}

TEST(FluidRun, ANonPhysicalStateExitsThreeNamingTheCell) {
  const fs::path out = fs::temp_directory_path() / "thinfsi_run_blowup";
  // A double rarefaction that opens a vacuum: with the exact Godunov flux the centre goes
  // non-physical. (Roe's flux, with its HLLE fallback, runs through.)
  const Result r =
      run(std::string(CASES_DIR) +
          "/sod_x.textproto --quiet --set numerics.cfl=0.9 --set numerics.flux=godunov "
          "--set 'initial.riemann.left={rho: 1 u: -10 p: 0.01}' "
          "--set 'initial.riemann.right={rho: 1 u: 10 p: 0.01}' --out " +
          out.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("non-physical state in cell (199, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("in step "), std::string::npos) << r.output;
  fs::remove_all(out);
}

}  // namespace
