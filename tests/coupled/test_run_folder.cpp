// A run folder reproduces itself: the coordinator writes the merged case (every --set applied) as
// case.textproto and its digest into summary.json; a run of that file gives the same bits. The
// three processes compare the digest in the handshake: a service started with another case is
// refused before the first step.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/case_digest.hpp"
#include "common/case_file.hpp"
#include "common/h5.hpp"
#include "coupled_case.pb.h"
#include "launch.hpp"

namespace {

using namespace thinfsi::testing;

// history.csv without its two wall-time columns (step_seconds, messaging_seconds: the 14th and
// 15th), which differ from run to run.
std::string history_without_timings(const fs::path& path) {
  std::istringstream in(slurp(path));
  std::string line, out;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    for (int column = 1; std::getline(fields, field, ','); ++column)
      if (column != 14 && column != 15) out += field + ',';
    out += '\n';
  }
  return out;
}

// The case without its leading comment lines (the first names the file and the --set options).
std::string case_body(const fs::path& path) {
  std::istringstream in(slurp(path));
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0) out += line + '\n';
  return out;
}

const std::string kShort = kRoot + "/cases/flexible_short.textproto";
const std::string kSets =
    " --set hold.max_steps=5 --set hold.max_time=0 --set end_time=0.0001 --set output.interval=0";

TEST(RunFolder, ReRunFromItsCaseTextprotoGivesTheSameBits) {
  const fs::path first = scratch("folder_first"), again = scratch("folder_again");
  const Result a =
      launch(kShort + kSets + " --quiet --no-plots --threads 1 --out " + first.string(), first);
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_TRUE(fs::exists(first / "case.textproto"));

  // The digest in summary.json is that of the merged case, and of the file written.
  thinfsi::CoupledCase merged;
  thinfsi::common::load_text_proto(kShort, merged);
  for (const char* set :
       {"hold.max_steps=5", "hold.max_time=0", "end_time=0.0001", "output.interval=0"})
    thinfsi::common::apply_override(merged, set);
  thinfsi::CoupledCase written;
  thinfsi::common::load_text_proto((first / "case.textproto").string(), written);
  const std::string digest = thinfsi::common::case_digest(merged);
  EXPECT_EQ(thinfsi::common::case_digest(written), digest);
  EXPECT_EQ(json_value(slurp(first / "summary.json"), "case_digest"), "\"" + digest + "\"");

  const Result b = launch((first / "case.textproto").string() +
                              " --quiet --no-plots --threads 1 --out " + again.string(),
                          again);
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_EQ(json_value(slurp(again / "summary.json"), "case_digest"), "\"" + digest + "\"");
  EXPECT_EQ(case_body(again / "case.textproto"), case_body(first / "case.textproto"));
  const std::string history = history_without_timings(first / "history.csv");
  EXPECT_GT(std::count(history.begin(), history.end(), '\n'), 10);  // held and coupled steps
  EXPECT_EQ(history_without_timings(again / "history.csv"), history);
  const thinfsi::common::H5Reader x((first / "fields_000001.h5").string()),
      y((again / "fields_000001.h5").string());
  for (const char* f : {"fields/rho", "fields/u", "fields/v", "fields/p", "fields/phi"})
    EXPECT_EQ(x.read(f), y.read(f)) << f;
  EXPECT_EQ(slurp(first / "out_00001.structure.csv"), slurp(again / "out_00001.structure.csv"));
}

TEST(RunFolder, AServiceStartedWithAnotherCaseIsRefusedNamingBothDigests) {
  const fs::path dir = scratch("folder_mismatch");
  // The hand-started service's files stay out of the run's folder (which must start empty).
  const fs::path own = scratch("folder_mismatch_service");
  const fs::path endpoint = own / "fluid.endpoint", pid_file = own / "fluid.pid";
  // A fluid service started by hand with one --set more than the run is given.
  const std::string start = std::string(THINFSI_BUILD) + "/bin/fluid_service --case " + kShort +
                            kSets + " --set numerics.cfl=0.3 --threads 1 --idle-timeout 60" +
                            " --endpoint-file " + endpoint.string() + " > " +
                            (own / "fluid.log").string() + " 2>&1 & echo $! > " + pid_file.string();
  ASSERT_EQ(std::system(start.c_str()), 0);
  for (int k = 0; k < 300 && !fs::exists(endpoint); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t fluid = static_cast<pid_t>(std::stol(slurp(pid_file)));
  ASSERT_TRUE(fs::exists(endpoint)) << slurp(own / "fluid.log");
  std::string ep = slurp(endpoint);
  ep.erase(ep.find_last_not_of("\n") + 1);

  const Result r = launch(kShort + kSets + " --quiet --no-plots --threads 1 --fluid-endpoint " +
                              ep + " --out " + dir.string(),
                          dir);
  ::kill(fluid, SIGTERM);

  thinfsi::CoupledCase run, service;
  thinfsi::common::load_text_proto(kShort, run);
  for (const char* set :
       {"hold.max_steps=5", "hold.max_time=0", "end_time=0.0001", "output.interval=0"})
    thinfsi::common::apply_override(run, set);
  service = run;
  thinfsi::common::apply_override(service, "numerics.cfl=0.3");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("CASE_MISMATCH"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the coordinator runs the case with digest " +
                          thinfsi::common::case_digest(run)),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("parsed a case with digest " + thinfsi::common::case_digest(service)),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the same --set options"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
