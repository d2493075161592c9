#include "common/case_checks.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/case_file.hpp"

namespace thinfsi::common {
namespace {

namespace pb = google::protobuf;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void walk(const pb::Message& msg, const std::string& prefix, std::vector<std::string>& out) {
  const pb::Reflection* r = msg.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(msg, &fields);  // the fields that are set (proto3: the non-default ones)
  for (const pb::FieldDescriptor* f : fields) {
    const std::string key = prefix + f->name();
    const int n = f->is_repeated() ? r->FieldSize(msg, f) : 1;
    for (int k = 0; k < n; ++k) {
      const std::string at = f->is_repeated() ? key + "[" + std::to_string(k) + "]" : key;
      double v = 0;
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
          v = f->is_repeated() ? r->GetRepeatedDouble(msg, f, k) : r->GetDouble(msg, f);
          break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT:
          v = f->is_repeated() ? r->GetRepeatedFloat(msg, f, k) : r->GetFloat(msg, f);
          break;
        case pb::FieldDescriptor::CPPTYPE_MESSAGE:
          walk(f->is_repeated() ? r->GetRepeatedMessage(msg, f, k) : r->GetMessage(msg, f),
               at + ".", out);
          continue;
        default:
          continue;
      }
      if (!std::isfinite(v)) out.push_back(at + " = " + num(v));
    }
  }
}

}  // namespace

std::vector<std::string> non_finite_fields(const pb::Message& msg) {
  std::vector<std::string> out;
  walk(msg, "", out);
  return out;
}

void require_finite(const pb::Message& msg, const std::string& origin, const std::string& prefix) {
  const std::vector<std::string> bad = non_finite_fields(msg);
  if (bad.empty()) return;
  std::string text = origin + ": invalid case:";
  for (const std::string& b : bad)
    text += "\n  " + prefix + b + ": must be a finite number (inf and nan are not values)";
  throw CaseError(text);
}

std::optional<double> available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) return double(pages) * double(page);
  return std::nullopt;
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6)
    bytes /= 1000, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %s", bytes, units[u]);
  return buf;
}

void require_memory(const std::vector<MemoryPart>& parts, std::optional<double> available,
                    const std::string& origin) {
  double total = 0;
  for (const MemoryPart& p : parts)
    total += p.bytes;
  if (!available || total <= *available) return;
  std::string text = origin + ": the case needs about " + format_bytes(total) +
                     " of memory and there is " + format_bytes(*available) +
                     " available (MemAvailable in /proc/meminfo):";
  for (const MemoryPart& p : parts)
    text += "\n  " + p.what + ": " + format_bytes(p.bytes);
  text += "\n  use a coarser grid or fewer rod elements, or run where there is more memory";
  throw CaseError(text);
}

}  // namespace thinfsi::common