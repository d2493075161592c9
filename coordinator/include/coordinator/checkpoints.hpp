// The coordinator's side of checkpoint and restart. A checkpoint is the two services' files
// (<dir>/checkpoint_NNNNNNNN.fluid, .structure) plus the record <dir>/checkpoint.json, written
// last and atomically (temp file + rename): a crash while the services write leaves the previous
// record, which names the previous, complete files (those are kept until a newer record exists).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace thinfsi::coordinator {

struct CheckpointRecord {
  std::string prefix;  // file prefix relative to the checkpoint folder
  std::string phase;   // "held" or "coupled"
  std::int64_t held_steps = 0;
  double held_time = 0.0;                   // the fluid's time in the held phase
  std::int64_t steps = 0;                   // coupled steps
  double time = 0.0;                        // coupled time
  int output_index = 0;                     // outputs written so far
  std::int64_t history_lines = 0;           // lines of history.csv that belong to the run so far
  double middle0_x = 0.0, middle0_y = 0.0;  // the structure's middle point at the start
};

// Writes dir/checkpoint.json atomically.
void write_record(const std::string& dir, const CheckpointRecord& record);
// Reads dir/checkpoint.json; nothing if there is none. Throws std::invalid_argument naming the
// file and what is wrong if it exists but cannot be read, is not JSON or lacks a field.
std::optional<CheckpointRecord> read_record(const std::string& dir);
// Removes the checkpoint files of `dir` other than those of `keep` and `previous`.
void prune_checkpoints(const std::string& dir, const std::string& keep,
                       const std::string& previous);

}  // namespace thinfsi::coordinator
