// The whole coupled case checked before anything starts (coordinator/app/case_check.hpp): every
// bad value named with its key, its value and the rule, with the services' own rules.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "case_check.hpp"
#include "common/case_file.hpp"
#include "coupled_case.pb.h"

namespace {

namespace fs = std::filesystem;
const std::string kRoot = THINFSI_ROOT;
const std::string kFlexible = kRoot + "/cases/flexible.textproto";
constexpr double kMemory = 16e9;  // what the checks are told there is

std::string error_of(const thinfsi::CoupledCase& c) {
  try {
    thinfsi::coordinator::check_coupled_case(c, "flexible.textproto", kMemory);
  } catch (const thinfsi::common::CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

thinfsi::CoupledCase flexible(const std::vector<std::string>& overrides) {
  thinfsi::CoupledCase c;
  thinfsi::common::load_text_proto(kFlexible, c);
  for (const std::string& o : overrides)
    thinfsi::common::apply_override(c, o);
  return c;
}

TEST(CoupledCheck, EveryCoupledCaseShippedPasses) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kRoot + "/cases")) {
    thinfsi::CoupledCase c;
    std::ifstream in(entry.path());
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    if (text.find("\nstructure {") == std::string::npos) continue;
    thinfsi::common::load_text_proto(entry.path().string(), c);
    EXPECT_NO_THROW(thinfsi::coordinator::check_coupled_case(c, entry.path().string(), kMemory))
        << entry.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

struct Bad {
  std::vector<std::string> overrides;
  std::string expected;  // a line of the message
};

class CoupledCheckRefuses : public testing::TestWithParam<Bad> {};

TEST_P(CoupledCheckRefuses, NamingTheKeyTheValueAndTheRule) {
  const std::string e = error_of(flexible(GetParam().overrides));
  EXPECT_EQ(e.rfind("flexible.textproto: ", 0), 0u) << e;
  EXPECT_NE(e.find(GetParam().expected), std::string::npos) << e;
}

const std::string kFinite = ": must be a finite number (inf and nan are not values)";

INSTANTIATE_TEST_SUITE_P(
    Values, CoupledCheckRefuses,
    testing::Values(
        Bad{{"end_time=inf"}, "\n  end_time = inf" + kFinite},
        Bad{{"grid.lx=inf"}, "\n  grid.lx = inf" + kFinite},
        Bad{{"end_time=1e400"}, "\n  end_time = inf" + kFinite},  // the parser's overflow
        Bad{{"grid.origin.x=nan"}, "\n  grid.origin.x = nan" + kFinite},
        Bad{{"structure.material.youngs_modulus=nan"},
            "\n  structure.material.youngs_modulus = nan" + kFinite},
        Bad{{"structure.newmark.beta=nan"}, "\n  structure.newmark.beta = nan" + kFinite},
        Bad{{"gas.gamma=-1.4"}, "\n  gas.gamma: must be greater than 1 (got -1.4)"},
        Bad{{"numerics.cfl=5"}, "\n  numerics.cfl: must be in (0, 1] (got 5)"},
        Bad{{"numerics.ghost_order=3"},
            "\n  numerics.ghost_order: must be 1 (constant along the normal, the paper's) or 2 "
            "(linear, with the tip treatment of the load); got 3"},
        Bad{{"numerics.time_integrator=rk4"},
            "\n  numerics.time_integrator: unknown time integrator 'rk4'; choose one of: "
            "midpoint_rk2 (the paper's, the default), ssp_rk2, ssp_rk3"},
        Bad{{"numerics.limiter=minmod"},
            "\n  numerics.limiter: unknown limiter 'minmod'; choose one of: van_leer (the "
            "paper's, the default), mc, koren"},
        Bad{{"grid.nx=0"}, "\n  grid.nx: must be at least 1 (got 0)"},
        Bad{{"structure.material.density=-1"},
            "\n  structure.material.density = -1: must be > 0 (density in kg/m^3, e.g. 1000)"},
        Bad{{"structure.newmark.beta=0.7"},
            "\n  structure.newmark.beta = 0.7: must lie in (0, 0.5]"},
        Bad{{"structure.quadrature_points_per_element=7"},
            "\n  structure.quadrature_points_per_element = 7: must lie in 1 .. 4 (0 means 2)"},
        Bad{{"structure.geometry.straight.end.y=10"},
            "\n  structure.geometry.straight.end: (2, 10) lies outside the fluid's domain [0, 5.2] "
            "x "
            "[0, 9.6]; move the structure or enlarge the grid"},
        Bad{{"structure.solver=fem"},
            "\n  structure.solver: 'fem' is not one of: rod, rigid, python"},
        Bad{{"structure.rigid.motion=free"},
            "\n  structure.rigid: is for solver \"rigid\"; this structure's solver is \"rod\""},
        Bad{{"structure.solver=rigid", "structure.rigid.motion=spin"},
            "\n  structure.rigid.motion: \"spin\" is not one of: held, free"},
        Bad{{"structure.solver=rigid", "structure.rigid.motion=free"},
            "\n  structure.rigid.mass_per_length: 0: a free rigid structure needs its mass"},
        Bad{{"end_time=0"}, "\n  end_time: the coupled phase needs an end"},
        Bad{{"end_time=-1"}, "\n  end_time: -1: must be >= 0 (s)"},
        Bad{{"max_steps=-5"}, "\n  max_steps: -5: must be >= 0 (0: no limit)"},
        Bad{{"hold.tolerance=-1"}, "\n  hold.tolerance: -1: must be >= 0"},
        Bad{{"hold.max_time=0", "hold.tolerance=0"},
            "\n  hold: the held phase needs an end: max_time, max_steps or tolerance"},
        Bad{{"output.interval=-1"}, "\n  output.interval: -1: must be >= 0"},
        Bad{{"output.checkpoint_interval=-1"}, "\n  output.checkpoint_interval: -1: must be >= 0"},
        Bad{{"coupling.scheme=semi"},
            "\n  coupling.scheme: \"semi\": use \"explicit\" or \"implicit\""},
        Bad{{"coupling.scheme=implicit", "coupling.acceleration=broyden"},
            "\n  coupling.acceleration: \"broyden\": use \"constant\", \"aitken\" or \"iqn-ils\""},
        Bad{{"coupling.scheme=implicit", "coupling.relaxation=2"},
            "\n  coupling.relaxation: 2: must be in (0, 1]"},
        Bad{{"coupling.scheme=implicit", "coupling.max_iterations=-3"},
            "\n  coupling.max_iterations: -3: must be 1 to 1000"},
        Bad{{"coupling.acceleration=aitken"},
            "\n  coupling.scheme: the explicit scheme takes no acceleration, relaxation"},
        // The memory: 10^12 cells are more than any machine has; a rod of 10^7 elements is more
        // than the 16 GB the check is told there is.
        Bad{{"grid.nx=1000000", "grid.ny=1000000"}, "the case needs about 250 TB of memory"},
        Bad{{"structure.geometry.straight.n_elements=10000000"},
            "the case needs about 40 GB of memory and there is 16 GB available"}));

TEST(CoupledCheck, InfinityIsBlamedOnItsKeyAlone) {
  const std::string e = error_of(flexible({"gas.gamma=inf"}));
  EXPECT_EQ(e, "flexible.textproto: invalid case:\n  gas.gamma = inf" + kFinite);
}

TEST(CoupledCheck, EveryProblemAtOnce) {
  const std::string e = error_of(flexible({"gas.gamma=-1.4", "numerics.cfl=5", "max_steps=-1"}));
  EXPECT_NE(e.find("\n  max_steps: -1"), std::string::npos) << e;
  EXPECT_NE(e.find("\n  gas.gamma: must be greater than 1"), std::string::npos) << e;
  EXPECT_NE(e.find("\n  numerics.cfl: must be in (0, 1]"), std::string::npos) << e;
}

TEST(CoupledCheck, ANameThatCannotNameAFolder) {
  for (const std::string name : {"a\"b", "a\\b", "a/b", "a b"}) {
    thinfsi::CoupledCase c = flexible({});
    c.set_name(name);
    const std::string e = error_of(c);
    EXPECT_NE(e.find("\n  name: '" + name + "': use letters, digits, '_', '-', '.' only"),
              std::string::npos)
        << e;
  }
}

TEST(CoupledCheck, ARigidStructureNeedsItsGeometry) {
  thinfsi::CoupledCase c;
  thinfsi::common::load_text_proto(kRoot + "/cases/plate_18.textproto", c);
  c.mutable_structure()->clear_geometry();
  EXPECT_NE(error_of(c).find("\n  structure.geometry: missing"), std::string::npos) << error_of(c);
}

TEST(CoupledCheck, FluidAndRodTogetherMustFit) {
  // Each part fits in 16 GB alone; together they do not.
  const std::string e = error_of(
      flexible({"grid.nx=7000", "grid.ny=7000", "structure.geometry.straight.n_elements=1000000"}));
  EXPECT_NE(e.find("the case needs about 16.3 GB of memory and there is 16 GB available"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("\n  fluid: "), std::string::npos) << e;
  EXPECT_NE(e.find("\n  rod: "), std::string::npos) << e;
}

TEST(CoupledCheck, AFluidOnOtherHostsIsNotCountedHere) {
  // 10^10 cells (about 2.5 TB) cannot be on this host; on other hosts (coordinator
  // --fluid-elsewhere, launch.sh --hostfile) their ranks check their own memory, and this host
  // holds the rod.
  const thinfsi::CoupledCase c = flexible({"grid.nx=100000", "grid.ny=100000"});
  EXPECT_NE(error_of(c).find("the case needs about 2.5 TB of memory"), std::string::npos)
      << error_of(c);
  EXPECT_NO_THROW(thinfsi::coordinator::check_coupled_case(c, "flexible.textproto", kMemory,
                                                           /*fluid_here=*/false));
  // The rod still counts.
  const thinfsi::CoupledCase rod = flexible(
      {"grid.nx=100000", "grid.ny=100000", "structure.geometry.straight.n_elements=10000000"});
  try {
    thinfsi::coordinator::check_coupled_case(rod, "flexible.textproto", kMemory, false);
    ADD_FAILURE() << "a rod of 10^7 elements passed in 16 GB";
  } catch (const thinfsi::common::CaseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the case needs about 40 GB of memory"), std::string::npos) << m;
    EXPECT_EQ(m.find("\n  fluid: "), std::string::npos) << m;
  }
}

TEST(OutputFolder, ANewFolderUnderAWritableOneIsFine) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_inputs_out_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  EXPECT_EQ(thinfsi::coordinator::output_folder_problem((d / "a/b").string()), "");
  EXPECT_FALSE(fs::exists(d / "a"));  // nothing made
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(OutputFolder, UnderAFileOrInAReadOnlyFolderIsRefused) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_inputs_file_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "f") << "x";
  EXPECT_EQ(thinfsi::coordinator::output_folder_problem((d / "f/run").string()),
            "--out " + (d / "f/run").string() + ": " + (d / "f").string() +
                " is a file, not a folder; choose an output folder elsewhere");
  // /proc/self takes no new file, not even from root.
  const std::string e = thinfsi::coordinator::output_folder_problem("/proc/self");
  EXPECT_EQ(e.rfind("--out /proc/self: cannot write in /proc/self (", 0), 0u) << e;
}

}  // namespace
