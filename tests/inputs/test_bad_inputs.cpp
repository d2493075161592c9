// Bad inputs through the real executables: each refused with exit status 2 and a message that
// names the file, the key, the value and the rule, before any process starts and before anything
// is written (docs/reliability.md, "Bad inputs").
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kRoot = THINFSI_ROOT;
const std::string kBin = std::string(THINFSI_BUILD) + "/bin/";
const std::string kFlexible = kRoot + "/cases/flexible.textproto";
const std::string kFinite = ": must be a finite number (inf and nan are not values)";

struct Result {
  int status;
  std::string output;
};

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_bad_inputs_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Result run(const std::string& cmd, const fs::path& dir) {
  const fs::path log = dir / "command.log";
  const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
}

std::string launcher() {
  return "THINFSI_BUILD_DIR=" + std::string(THINFSI_BUILD) + " bash " + kRoot +
         "/deploy/launch.sh ";
}

// A case file in `dir` from a text.
std::string write_case(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "case.textproto";
  std::ofstream(p) << text;
  return p.string();
}

// --- The launcher: bad values over --set -------------------------------------------------------

struct SetRow {
  std::string name;      // the test's name
  std::string sets;      // --set arguments
  std::string expected;  // a line of the message
};

class LauncherRefusesSet : public testing::TestWithParam<SetRow> {};

TEST_P(LauncherRefusesSet, WithExit2AndNothingStarted) {
  const fs::path dir = scratch("set_" + GetParam().name);
  const fs::path out = dir / "out";
  const Result r =
      run(launcher() + kFlexible + " --out " + out.string() + " " + GetParam().sets, dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("coordinator: " + kFlexible + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(GetParam().expected), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("serving"), std::string::npos) << r.output;  // no service started
  EXPECT_FALSE(fs::exists(out)) << "the output folder was created";
}

INSTANTIATE_TEST_SUITE_P(
    Values, LauncherRefusesSet,
    testing::Values(
        SetRow{"end_time_inf", "--set end_time=inf", "\n  end_time = inf" + kFinite},
        SetRow{"lx_inf", "--set grid.lx=inf", "\n  grid.lx = inf" + kFinite},
        SetRow{"origin_nan", "--set grid.origin.x=nan", "\n  grid.origin.x = nan" + kFinite},
        SetRow{"gamma_inf", "--set gas.gamma=inf", "\n  gas.gamma = inf" + kFinite},
        SetRow{"gamma_negative", "--set gas.gamma=-1.4",
               "\n  gas.gamma: must be greater than 1 (got -1.4)"},
        SetRow{"cfl_5", "--set numerics.cfl=5", "\n  numerics.cfl: must be in (0, 1] (got 5)"},
        SetRow{"nx_0", "--set grid.nx=0", "\n  grid.nx: must be at least 1 (got 0)"},
        SetRow{"E_nan", "--set structure.material.youngs_modulus=nan",
               "\n  structure.material.youngs_modulus = nan" + kFinite},
        SetRow{"beta_nan", "--set structure.newmark.beta=nan",
               "\n  structure.newmark.beta = nan" + kFinite},
        SetRow{"beta_0_7", "--set structure.newmark.beta=0.7",
               "\n  structure.newmark.beta = 0.7: must lie in (0, 0.5]"},
        SetRow{"solver", "--set structure.solver=fem",
               "\n  structure.solver: 'fem' is not one of: rod, rigid, python"},
        SetRow{"huge_grid", "--set grid.nx=1000000 --set grid.ny=1000000",
               "\n  the case needs about 250 TB of memory and there is "},
        SetRow{"huge_rod", "--set structure.geometry.straight.n_elements=2000000000",
               "\n  the case needs about 8 TB of memory and there is "}),
    [](const testing::TestParamInfo<SetRow>& row) { return row.param.name; });

// --- The launcher: bad case files and output folders -------------------------------------------

TEST(LauncherRefusesFile, ANameWithAQuoteOrBackslash) {
  const fs::path dir = scratch("name");
  std::ifstream in(kFlexible);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  text.replace(text.find("name: \"flexible\""), 16, "name: \"fle\\\"x\\\\ible\"");
  const std::string path = write_case(dir, text);
  const Result r = run(launcher() + path + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("\n  name: 'fle\"x\\ible': use letters, digits, '_', '-', '.' only"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(LauncherRefusesFile, ANanInTheFile) {
  const fs::path dir = scratch("nan_file");
  std::ifstream in(kFlexible);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  text.replace(text.find("lx: 5.2"), 7, "lx: nan");
  const std::string path = write_case(dir, text);
  const Result r = run(launcher() + path + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("coordinator: " + path + ": invalid case:\n  grid.lx = nan" + kFinite),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(LauncherRefusesFile, AnEmptyFileAndAFolder) {
  const fs::path dir = scratch("empty");
  const std::string path = write_case(dir, "# only a comment\n");
  Result r = run(launcher() + path + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("coordinator: " + path + ": the case file sets no keys"),
            std::string::npos)
      << r.output;
  r = run(launcher() + dir.string() + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("coordinator: " + dir.string() + ": is a folder, not a case file"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(LauncherRefusesOut, AReadOnlyFolderOrOneUnderAFile) {
  const fs::path dir = scratch("out");
  Result r = run(launcher() + kFlexible + " --out /proc/self", dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("coordinator: --out /proc/self: cannot write in /proc/self ("),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("serving"), std::string::npos) << r.output;
  std::ofstream(dir / "file") << "x";
  r = run(launcher() + kFlexible + " --out " + (dir / "file/run").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "file").string() + " is a file, not a folder"), std::string::npos)
      << r.output;
}

// --- The executables on their own --------------------------------------------------------------

TEST(CoordinatorRefuses, ABadValueBeforeItConnectsOrWrites) {
  const fs::path dir = scratch("coordinator");
  const std::string ends = " --fluid tcp://127.0.0.1:9 --structure tcp://127.0.0.1:9";
  Result r = run(kBin + "coordinator --case " + kFlexible + " --set gas.gamma=inf --out " +
                     (dir / "out").string() + ends,
                 dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("\n  gas.gamma = inf" + kFinite), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  r = run(kBin + "coordinator --case " + kFlexible + " --out /proc/self" + ends, dir);
  EXPECT_EQ(r.status, 2) << r.output;  // not an abort (134)
  EXPECT_NE(r.output.find("--out /proc/self: cannot write in /proc/self"), std::string::npos)
      << r.output;
}

TEST(ServicesRefuse, ABadValueBeforeTheyListen) {
  const fs::path dir = scratch("services");
  const fs::path endpoint = dir / "endpoint";
  Result r = run(kBin + "fluid_service --case " + kFlexible +
                     " --set grid.origin.x=nan --endpoint-file " + endpoint.string(),
                 dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("fluid_service: " + kFlexible + ": invalid case:\n  grid.origin.x = nan"),
            std::string::npos)
      << r.output;
  r = run(kBin + "structure_service --case " + kFlexible +
              " --set structure.newmark.beta=0.7 --endpoint-file " + endpoint.string(),
          dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("structure_service: " + kFlexible + ": structure.newmark.beta = 0.7"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(endpoint));
}

TEST(StandaloneRunsRefuse, NonFiniteValuesAndHugeSizes) {
  const fs::path dir = scratch("standalone");
  const std::string sod = kRoot + "/cases/sod_x.textproto";
  Result r =
      run(kBin + "fluid_run " + sod + " --set grid.lx=inf --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("\n  grid.lx = inf" + kFinite), std::string::npos) << r.output;
  r = run(kBin + "fluid_run " + sod + " --set grid.nx=1000000 --set grid.ny=1000000 --out " +
              (dir / "out").string(),
          dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the case needs about 250 TB of memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const std::string rod = kRoot + "/cases/rod_cantilever.textproto";
  const std::string h5 = (dir / "rod.h5").string();
  r = run(kBin + "structure_run " + rod + " --set material.youngs_modulus=nan --output " + h5, dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("\n  material.youngs_modulus = nan" + kFinite), std::string::npos)
      << r.output;
  r = run(kBin + "structure_run " + rod +
              " --set geometry.straight.n_elements=2000000000 --output " + h5,
          dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the case needs about 42.6 TB of memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(h5));
}

}  // namespace
