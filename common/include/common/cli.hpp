// Command lines of the executables: CLI11 with the project's conventions.
//
//   CLI::App app{"what the program does", "NAME"};
//   thinfsi::common::cli::standard(app);           // --version prints "NAME thinfsi X.Y.Z"
//   app.add_option("--steps", steps, "how many steps");
//   thinfsi::common::cli::parse(app, argc, argv);  // --help, --version: print, exit 0; an unknown
//   option
//                                         // or a bad value: one line naming it, exit 2
//
// Exit status 2 means bad input in every executable of the project; checks made after parsing
// report through fail() so that they read the same.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/version.hpp"

namespace thinfsi::common::cli {

inline constexpr int kBadInput = 2;

// "NAME thinfsi X.Y.Z": what --version prints.
inline std::string version_line(const std::string& program) {
  return program + " " + kProjectName + " " + kProjectVersion;
}

// The flags every executable has besides CLI11's own -h/--help: --version.
inline void standard(CLI::App& app) {
  app.set_version_flag("--version", version_line(app.get_name()), "Print the version and exit");
}

// A check for a numeric option: the value must be a number >= `min`. A refusal reads
// "--opt: must be a number >= 0; got 'abc'".
inline CLI::Validator at_least(double min) {
  std::ostringstream bound;
  bound << min;
  const std::string b = bound.str();
  return CLI::Validator(
      [min, b](std::string& value) -> std::string {
        std::size_t used = 0;
        double v = 0;
        try {
          v = std::stod(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != value.size() || !(v >= min))
          return "must be a number >= " + b + "; got '" + value + "'";
        return "";
      },
      ">= " + b);
}

// A check for a named choice that `parse(value)` reads (for instance fluid::parse_limiter): a
// refusal is the std::invalid_argument message of the parser, which names the choices.
template <class Parse>
CLI::Validator parsed_by(Parse parse, std::string choices) {
  return CLI::Validator(
      [parse](std::string& value) -> std::string {
        try {
          (void)parse(value);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return "";
      },
      std::move(choices));
}

// A check for a process id of a parent (--parent-pid): a whole number > 1 (1 is init, which a
// process that lost its parent is handed to).
inline CLI::Validator parent_pid() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::size_t used = 0;
        long pid = 0;
        try {
          pid = std::stol(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != value.size() || pid <= 1)
          return "needs the process id of the parent (> 1); got '" + value + "'";
        return "";
      },
      "PID");
}

// Prints "NAME: problem; run with --help for the options" on stderr and exits 2.
[[noreturn]] inline void fail(const CLI::App& app, const std::string& problem) {
  std::cerr << app.get_name() << ": " << problem << "; run with --help for the options\n";
  std::exit(kBadInput);
}

// Parses the command line; exits 0 after --help or --version, 2 (through fail) on an error.
inline void parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help or --version: CLI11 prints them
    std::exit(app.exit(e));
  } catch (const CLI::ParseError& e) {
    // An argument it does not know is the first thing to say, before a missing required one.
    const std::vector<std::string> unknown = app.remaining();
    if (!unknown.empty() && dynamic_cast<const CLI::RequiredError*>(&e))
      fail(app, "The following argument was not expected: " + unknown.front());
    fail(app, e.what());
  }
}

}  // namespace thinfsi::common::cli