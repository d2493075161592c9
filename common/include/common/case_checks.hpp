// Checks every case shares, whatever its schema: no number may be infinite or NaN, and the case
// must fit in memory. Both run before anything is allocated or started.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace google::protobuf {
class Message;
}

namespace thinfsi::common {

// The key path and value of every double or float field of `msg` (at any depth, repeated fields
// as key[i]) that is infinite or NaN, e.g. "grid.origin.x = nan".
std::vector<std::string> non_finite_fields(const google::protobuf::Message& msg);

// Throws CaseError("origin: invalid case: ..." one line per key) when non_finite_fields is not
// empty. `prefix` goes before every key (e.g. "structure." for a part of a larger case).
void require_finite(const google::protobuf::Message& msg, const std::string& origin,
                    const std::string& prefix = "");

// The memory a new process can have without swapping: MemAvailable of /proc/meminfo, else the
// free physical pages (sysconf). Empty when neither can be read.
std::optional<double> available_memory_bytes();

// "1.5 GB", "320 MB", "12 kB": bytes in decimal units, three significant digits.
std::string format_bytes(double bytes);

// One part of a memory estimate: what it is, and its bytes.
struct MemoryPart {
  std::string what;  // e.g. "fluid: 4 fields x 4 doubles per cell on 264 x 484 cells"
  double bytes = 0;
};

// Throws CaseError when the parts need more than `available` bytes, listing each part and the
// total against what there is, with the fix. Does nothing when `available` is empty (unknown).
void require_memory(const std::vector<MemoryPart>& parts, std::optional<double> available,
                    const std::string& origin);

}  // namespace thinfsi::common