// The services' common command line (coupling/service_main.hpp): defaults, values, refusals.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "coupling/service_main.hpp"

namespace thinfsi::coupling {
namespace {

// Parses `args` as a service's command line with one option of its own, --case.
ServiceCommandLine parse(const std::vector<std::string>& args, std::string* case_path = nullptr) {
  CLI::App app{"a service", "service"};
  ServiceCommandLine out;
  std::string path;
  app.add_option("--case", path);
  add_service_options(app, out);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  app.parse(reversed);
  if (case_path) *case_path = path;
  return out;
}

// The refusal of `args`: the parser's or service_args_problem's message, empty if none.
std::string refusal(const std::vector<std::string>& args) {
  try {
    return service_args_problem(parse(args));
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
}

TEST(ServiceArgs, DefaultsAreALoopbackPortAndNoPinning) {
  std::string case_path;
  const ServiceCommandLine a = parse({"--case", "x.textproto"}, &case_path);
  EXPECT_EQ(a.endpoint, "tcp://127.0.0.1:*");
  EXPECT_EQ(a.io_cpu, -1);
  EXPECT_EQ(a.idle_timeout_s, 0.0);
  EXPECT_FALSE(a.allow_remote);
  EXPECT_EQ(case_path, "x.textproto");
  EXPECT_EQ(service_args_problem(a), "");
}

TEST(ServiceArgs, TakeTheIoCpuAndTheOtherValues) {
  EXPECT_EQ(parse({"--io-cpu", "1"}).io_cpu, 1);
  const ServiceCommandLine a = parse({"--io-cpu", "0", "--endpoint", "ipc:///tmp/s",
                                      "--endpoint-file", "/tmp/e", "--idle-timeout", "2.5"});
  EXPECT_EQ(a.io_cpu, 0);
  EXPECT_EQ(a.endpoint, "ipc:///tmp/s");
  EXPECT_EQ(a.endpoint_file, "/tmp/e");
  EXPECT_EQ(a.idle_timeout_s, 2.5);
}

TEST(ServiceArgs, RefuseABadIoCpuOrARemoteEndpointSayingWhy) {
  EXPECT_EQ(refusal({"--io-cpu", "one"}), "--io-cpu: needs a CPU number >= 0; got 'one'");
  EXPECT_EQ(refusal({"--io-cpu", "-2"}), "--io-cpu: needs a CPU number >= 0; got '-2'");
  EXPECT_EQ(refusal({"--io-cpu", "1x"}), "--io-cpu: needs a CPU number >= 0; got '1x'");
  EXPECT_NE(refusal({"--io-cpu"}).find("--io-cpu"), std::string::npos);
  EXPECT_EQ(refusal({"--idle-timeout", "soon"}),
            "--idle-timeout: must be a number >= 0; got 'soon'");
  EXPECT_NE(refusal({"--bogus"}).find("--bogus"), std::string::npos);
  EXPECT_NE(refusal({"--endpoint", "tcp://10.0.0.1:5555"}).find("not a loopback address"),
            std::string::npos);
  EXPECT_EQ(refusal({"--endpoint", "tcp://10.0.0.1:5555", "--allow-remote"}), "");
  EXPECT_EQ(parse({"--endpoint", "tcp://10.0.0.1:5555", "--allow-remote"}).endpoint,
            "tcp://10.0.0.1:5555");
}

}  // namespace
}  // namespace thinfsi::coupling
