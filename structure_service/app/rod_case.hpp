// From a structure case file (proto/rod_case.proto) to the values the rod library takes.
//
// Everything is checked here, before anything runs: a value out of range is refused with the case
// file, the key, the value and what would be accepted (common::CaseError).
#pragma once

#include <string>
#include <vector>

#include "rod/rod.hpp"

namespace rod_app {

struct PrescribedLoad {
  double pressure_difference = 0;  // p_minus - p_plus [Pa]
  rod::Vec2 tip_force;             // [N]
  double tip_moment = 0;           // [N m]
  double ramp_time = 0;            // [s]
  double factor(double t) const { return ramp_time > 0 ? std::min(1.0, t / ramp_time) : 1.0; }
};

struct RodSetup {
  std::string name;
  rod::RodParams params;
  double dt = 0, end_time = 0;
  PrescribedLoad load;
  std::string output_path;
  int output_interval = 1;
  std::string case_text;  // the case as run (overrides applied), for the output file
};

// Reads `path`, applies the overrides ("a.b.c=value"), checks every value.
RodSetup load_rod_case(const std::string& path, const std::vector<std::string>& overrides);

// The same from text (named `origin` in errors); for tests.
RodSetup parse_rod_case(const std::string& text, const std::string& origin,
                        const std::vector<std::string>& overrides = {});

}  // namespace rod_app
