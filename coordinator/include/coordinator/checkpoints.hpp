// The coordinator's side of checkpoint and restart. A checkpoint is the two services' files
// (<dir>/checkpoint_NNNNNNNN.fluid, .structure) plus the record <dir>/checkpoint.json, written
// last and atomically (temp file + rename): a crash while the services write leaves the previous
// record, which names the previous, complete files (those are kept until a newer record exists).
// The record holds each file's size and checksum (FNV-1a, 64 bits, over every byte), checked
// before a resume: a damaged or truncated file stops the resume with an error naming it.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace thinfsi::coordinator {

// A file of a checkpoint as the record remembers it.
struct CheckpointFile {
  std::string name;  // relative to the checkpoint folder
  std::uint64_t bytes = 0;
  std::uint64_t fnv1a64 = 0;
};

struct CheckpointRecord {
  std::string prefix;    // file prefix relative to the checkpoint folder
  std::string previous;  // the checkpoint before (kept as well), "" if none
  std::string phase;     // "held" or "coupled"
  std::int64_t held_steps = 0;
  double held_time = 0.0;                   // the fluid's time in the held phase
  std::int64_t steps = 0;                   // coupled steps
  double time = 0.0;                        // coupled time
  int output_index = 0;                     // outputs written so far
  std::int64_t history_lines = 0;           // lines of history.csv that belong to the run so far
  double middle0_x = 0.0, middle0_y = 0.0;  // the structure's middle point at the start
  std::vector<CheckpointFile> files;        // the services' files (empty in an older record)
};

// A checkpoint that cannot be used: missing, damaged or of another size than was written.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Size and FNV-1a checksum of a file. Throws CheckpointError if it cannot be read.
CheckpointFile describe_file(const std::string& dir, const std::string& name);
// Checks every file of the record against its size and checksum; throws CheckpointError naming
// the first that differs, with what was recorded and what is there.
void verify_files(const std::string& dir, const CheckpointRecord& record);

// Writes dir/checkpoint.json atomically. Throws std::runtime_error if it cannot (the previous
// record then stays, and no partial file is left).
void write_record(const std::string& dir, const CheckpointRecord& record);
// Reads dir/checkpoint.json; nothing if there is none. Throws CheckpointError naming the file if
// it exists but cannot be read.
std::optional<CheckpointRecord> read_record(const std::string& dir);
// Removes the files of the checkpoint `prefix` (prefix.fluid, prefix.structure and their partial
// files) from `dir`, and nothing else: only a prefix of the form checkpoint_NNNNNNNN is accepted.
void remove_checkpoint(const std::string& dir, const std::string& prefix);

}  // namespace thinfsi::coordinator
