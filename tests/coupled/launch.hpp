// Running deploy/launch.sh from a test: a scratch folder, the launcher's status and output, and
// values from the summary.json it leaves.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/json_file.hpp"

namespace thinfsi::testing {

namespace fs = std::filesystem;

inline const std::string kRoot = THINFSI_ROOT;

struct Result {
  int status;
  std::string output;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_coupled_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline Result launch(const std::string& args, const fs::path& dir) {
  const std::string log = (dir / "launch.log").string();
  const std::string cmd = "THINFSI_BUILD_DIR=" + std::string(THINFSI_BUILD) + " bash " + kRoot +
                          "/deploy/launch.sh " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(log)};
}

// A top-level value of summary.json's text as JSON text (a number as written, a string quoted);
// empty when the text is not JSON or has no such key.
inline std::string json_value(const std::string& json, const std::string& key) {
  const thinfsi::common::Json j = thinfsi::common::Json::parse(json, nullptr, false);
  return j.is_object() && j.contains(key) ? j[key].dump() : "";
}

}  // namespace thinfsi::testing
