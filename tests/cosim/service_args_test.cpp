// The services' common command line (coupling/service_main.hpp): defaults, values, refusals.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/service_main.hpp"

namespace thinfsi::cosim {
namespace {

ServiceCommandLine parse(std::vector<std::string> args) {
  args.insert(args.begin(), "service");
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  return parse_service_args(static_cast<int>(argv.size()), argv.data());
}

std::string refusal(const std::vector<std::string>& args) {
  try {
    parse(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ServiceArgs, DefaultsAreALoopbackPortAndNoPinning) {
  const ServiceCommandLine a = parse({"--case", "x.textproto"});
  EXPECT_EQ(a.endpoint, "tcp://127.0.0.1:*");
  EXPECT_EQ(a.io_cpu, -1);
  EXPECT_EQ(a.rest, (std::vector<std::string>{"--case", "x.textproto"}));
}

TEST(ServiceArgs, TakeTheIoCpu) {
  EXPECT_EQ(parse({"--io-cpu", "1"}).io_cpu, 1);
  EXPECT_EQ(parse({"--io-cpu", "0", "--endpoint", "ipc:///tmp/s"}).io_cpu, 0);
}

TEST(ServiceArgs, RefuseABadIoCpuOrARemoteEndpointSayingWhy) {
  EXPECT_NE(refusal({"--io-cpu", "one"}).find("--io-cpu needs a CPU number >= 0; got 'one'"),
            std::string::npos);
  EXPECT_NE(refusal({"--io-cpu", "-2"}).find("got '-2'"), std::string::npos);
  EXPECT_NE(refusal({"--io-cpu", "1x"}).find("got '1x'"), std::string::npos);
  EXPECT_NE(refusal({"--io-cpu"}).find("--io-cpu needs a value"), std::string::npos);
  EXPECT_NE(refusal({"--endpoint", "tcp://10.0.0.1:5555"}).find("not a loopback address"),
            std::string::npos);
  EXPECT_EQ(parse({"--endpoint", "tcp://10.0.0.1:5555", "--allow-remote"}).endpoint,
            "tcp://10.0.0.1:5555");
}

}  // namespace
}  // namespace thinfsi::cosim
