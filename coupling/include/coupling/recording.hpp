// A run's messages in one file (docs/recording.md): every request the coordinator sends and
// every reply it receives, with the peer, the direction and the time, exactly the bytes of the
// wire (serialized Envelopes). No protobuf here: the bytes are stored as they are.
//
// The file: the 8 bytes "THINFREC", a little-endian uint32 format version (1), then one record
// per message:
//   uint8 direction (0 request to the service, 1 reply from it), uint8 peer (1 fluid,
//   2 structure: the Role numbers), uint16 the structure's index in the case's `structures`
//   (0 for the fluid and for a case with one structure), float64 seconds since the recording
//   began, uint32 length, then `length` bytes of one Envelope.
// All numbers little-endian. A run cut short leaves a file whose last record may be partial;
// read_recording() keeps the whole records before it and says so.
//
// The records are gathered in memory and written with one system call at the end of each step
// (Recorder::flush(), which the coordinator's run loop calls after every step) or when more than
// the buffer's size is gathered: a coordinator killed mid-run leaves every record up to its last
// whole step in the file, and, if the kill lands inside that write, the pages of the step being
// written that went out before it (Linux stops a killed process's write between pages).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "coupling/messages.hpp"

namespace thinfsi::coupling {

inline constexpr char kRecordingMagic[8] = {'T', 'H', 'I', 'N', 'F', 'R', 'E', 'C'};
inline constexpr std::uint32_t kRecordingVersion = 1;

enum class Direction : std::uint8_t { request = 0, reply = 1 };

struct RecordedMessage {
  Direction direction = Direction::request;
  Role peer = Role::unspecified;
  int structure = 0;     // which structure (its index in the case), 0 for the fluid
  double seconds = 0.0;  // since the recording began
  std::string bytes;     // one serialized Envelope
};

// What a Recorder gathers before it writes without waiting for flush(): a few hundred coupled
// steps of the paper's rod (18.6 KB a step), a held step's messages many times over.
inline constexpr std::size_t kRecorderBufferBytes = std::size_t(4) << 20;

// Appends messages to a recording file. Thread-safe. The records go to the file by flush(), when
// more than `buffer_bytes` are gathered, and when the recorder is destroyed.
class Recorder {
 public:
  // Creates (truncates) `path`, never through a symbolic link put at that name (O_NOFOLLOW);
  // throws std::runtime_error naming it if it cannot be written.
  explicit Recorder(const std::string& path, std::size_t buffer_bytes = kRecorderBufferBytes);
  ~Recorder();  // writes what is gathered, as flush() but without throwing
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // `structure`: the structure's index (0 for the fluid). Never throws for the file: a write that
  // fails here is reported by the next flush().
  void record(Direction direction, Role peer, std::string_view bytes, int structure = 0);
  // Every record so far into the file (one write system call); throws std::runtime_error naming
  // the file and the reason if a write failed (a full disk) since the last flush().
  void flush();
  const std::string& path() const { return path_; }
  std::int64_t writes() const { return writes_; }  // write system calls so far

 private:
  void write_gathered();  // with mutex_ held

  std::string path_;
  int fd_ = -1;
  std::size_t buffer_bytes_;
  std::string gathered_;  // whole records not yet in the file
  std::string failure_;   // the first write that failed, for flush()
  std::atomic<std::int64_t> writes_ = 0;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
};

struct Recording {
  std::vector<RecordedMessage> messages;
  bool truncated = false;       // the file ended inside a record (a run cut short)
  std::size_t whole_bytes = 0;  // the file's bytes up to the end of its last whole record
  std::size_t file_bytes = 0;   // all of the file's bytes
};

// Reads a whole recording. Throws std::invalid_argument naming the file and the byte offset for
// a file that is not a recording (wrong magic or version, a length beyond the file's end is
// `truncated` instead).
Recording read_recording(const std::string& path);
// The same from bytes in memory (`what` names them in errors).
Recording parse_recording(std::string_view bytes, const std::string& what);

// One line for a message: "KIND seq N" and the sizes of its arrays, e.g.
// "SET_INTERFACE seq 7: 41 points, 41 velocities, thickness 0.0008". Never throws: bytes that do
// not decode give "undecodable (...)".
std::string summary(std::string_view bytes);
// Every field of a message, one per line, arrays in full (%.17g: the exact doubles).
std::string details(const Message& message);

// The bytes of a reply as compared by a replay: decoded, the service time and a HELLO_REPLY's
// session token (which no two runs share) cleared, and encoded again. Bytes that do not decode are
// returned as they are.
std::string comparable_reply(std::string_view bytes);

}  // namespace thinfsi::coupling
