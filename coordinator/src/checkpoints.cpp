#include "coordinator/checkpoints.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace thinfsi::coordinator {
namespace fs = std::filesystem;

void write_record(const std::string& dir, const CheckpointRecord& r) {
  const fs::path path = fs::path(dir) / "checkpoint.json";
  const fs::path tmp = fs::path(dir) / "checkpoint.json.partial";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out.precision(17);
    out << "{\n  \"prefix\": \"" << r.prefix << "\",\n  \"phase\": \"" << r.phase
        << "\",\n  \"held_steps\": " << r.held_steps << ",\n  \"held_time\": " << r.held_time
        << ",\n  \"steps\": " << r.steps << ",\n  \"time\": " << r.time
        << ",\n  \"output_index\": " << r.output_index
        << ",\n  \"history_lines\": " << r.history_lines << ",\n  \"middle0_x\": " << r.middle0_x
        << ",\n  \"middle0_y\": " << r.middle0_y << "\n}\n";
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write the checkpoint record");
  }
  fs::rename(tmp, path);
}

std::optional<CheckpointRecord> read_record(const std::string& dir) {
  const fs::path path = fs::path(dir) / "checkpoint.json";
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  auto field = [&](const std::string& key) {
    const std::regex re("\"" + key + "\": \"?([^\",\\n]*)\"?");
    std::smatch m;
    if (!std::regex_search(s, m, re))
      throw std::runtime_error(
          path.string() + ": no '" + key +
          "' in the checkpoint record; it is damaged (delete it to start over)");
    return m[1].str();
  };
  CheckpointRecord r;
  try {
    r.prefix = field("prefix");
    r.phase = field("phase");
    r.held_steps = std::stoll(field("held_steps"));
    r.held_time = std::stod(field("held_time"));
    r.steps = std::stoll(field("steps"));
    r.time = std::stod(field("time"));
    r.output_index = std::stoi(field("output_index"));
    r.history_lines = std::stoll(field("history_lines"));
    r.middle0_x = std::stod(field("middle0_x"));
    r.middle0_y = std::stod(field("middle0_y"));
  } catch (const std::logic_error&) {  // std::stoll and friends: invalid_argument, out_of_range
    throw std::runtime_error(path.string() +
                             ": a value of the checkpoint record is not a number or out of range; "
                             "it is damaged (delete it to start over)");
  }
  return r;
}

void prune_checkpoints(const std::string& dir, const std::string& keep,
                       const std::string& previous) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("checkpoint_", 0) != 0) continue;
    const std::string stem = name.substr(0, name.find('.'));
    if (stem != keep && stem != previous) fs::remove(entry.path());
  }
}

}  // namespace thinfsi::coordinator
