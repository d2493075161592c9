#include "coordinator/checkpoints.hpp"

#include <filesystem>
#include <stdexcept>

#include "common/json_file.hpp"

namespace thinfsi::coordinator {
namespace fs = std::filesystem;

void write_record(const std::string& dir, const CheckpointRecord& r) {
  common::Json j;
  j["prefix"] = r.prefix;
  j["phase"] = r.phase;
  j["held_steps"] = r.held_steps;
  j["held_time"] = r.held_time;
  j["steps"] = r.steps;
  j["time"] = r.time;
  j["output_index"] = r.output_index;
  j["history_lines"] = r.history_lines;
  j["middle0_x"] = r.middle0_x;
  j["middle0_y"] = r.middle0_y;
  common::write_json_file((fs::path(dir) / "checkpoint.json").string(), j);
}

std::optional<CheckpointRecord> read_record(const std::string& dir) {
  const fs::path path = fs::path(dir) / "checkpoint.json";
  if (!fs::exists(path)) return std::nullopt;
  const std::string name = path.string();
  try {
    const common::Json j = common::read_json_file(name);
    CheckpointRecord r;
    r.prefix = common::json_member<std::string>(j, "prefix", name);
    r.phase = common::json_member<std::string>(j, "phase", name);
    r.held_steps = common::json_member<std::int64_t>(j, "held_steps", name);
    r.held_time = common::json_member<double>(j, "held_time", name);
    r.steps = common::json_member<std::int64_t>(j, "steps", name);
    r.time = common::json_member<double>(j, "time", name);
    r.output_index = common::json_member<int>(j, "output_index", name);
    r.history_lines = common::json_member<std::int64_t>(j, "history_lines", name);
    r.middle0_x = common::json_member<double>(j, "middle0_x", name);
    r.middle0_y = common::json_member<double>(j, "middle0_y", name);
    return r;
  } catch (const common::JsonFileError& e) {
    throw std::invalid_argument(std::string(e.what()) +
                                "; the checkpoint record is damaged (delete it to start over)");
  }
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
