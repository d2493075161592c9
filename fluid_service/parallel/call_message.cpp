#include "call_message.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace thinfsi::fluid_parallel {
namespace {

constexpr std::size_t kFlagsAt = 4, kTotalAt = 8, kArgumentsAt = 16;  // after the call (int32)
constexpr std::int32_t kUndoFirst = 1;

std::uint64_t total_of(const std::vector<char>& bytes) {
  std::uint64_t total = 0;
  std::memcpy(&total, bytes.data() + kTotalAt, sizeof total);
  return total;
}

}  // namespace

CallMessage::CallMessage(int call) : bytes_(kArgumentsAt, 0), read_(kArgumentsAt), sending_(true) {
  const std::int32_t c = call;
  std::memcpy(bytes_.data(), &c, sizeof c);
}

CallMessage::CallMessage() : bytes_(kHeadBytes, 0), read_(kArgumentsAt) {}

void CallMessage::put_bytes(const void* p, std::size_t n) {
  if (!sending_ || sealed_)
    throw std::logic_error("fluid ranks: an argument put into a call message already sent");
  const char* c = static_cast<const char*>(p);
  bytes_.insert(bytes_.end(), c, c + n);
}

void CallMessage::put(double x) {
  put_bytes(&x, sizeof x);
}

void CallMessage::put(std::int64_t x) {
  put_bytes(&x, sizeof x);
}

void CallMessage::put(const std::vector<double>& v) {
  const std::uint64_t n = v.size();
  put_bytes(&n, sizeof n);
  put_bytes(v.data(), n * sizeof(double));
}

void CallMessage::put(const std::string& s) {
  const std::uint64_t n = s.size();
  put_bytes(&n, sizeof n);
  put_bytes(s.data(), n);
}

int CallMessage::call() const {
  std::int32_t c = 0;
  std::memcpy(&c, bytes_.data(), sizeof c);
  return c;
}

void CallMessage::set_undo_first() {
  if (!sending_ || sealed_)
    throw std::logic_error("fluid ranks: a call message's flags set once it was sent");
  std::int32_t f = 0;
  std::memcpy(&f, bytes_.data() + kFlagsAt, sizeof f);
  f |= kUndoFirst;
  std::memcpy(bytes_.data() + kFlagsAt, &f, sizeof f);
}

bool CallMessage::undo_first() const {
  std::int32_t f = 0;
  std::memcpy(&f, bytes_.data() + kFlagsAt, sizeof f);
  return (f & kUndoFirst) != 0;
}

void CallMessage::expect(std::uint64_t n, const char* what) const {
  const std::uint64_t total = total_of(bytes_);
  if (n > total || read_ > total - n || total > bytes_.size())
    throw std::logic_error("fluid ranks: call " + std::to_string(call()) + " has no " + what +
                           " at byte " + std::to_string(read_) + " of its " +
                           std::to_string(total) +
                           " (rank 0 and this rank disagree on its arguments)");
}

void CallMessage::get_bytes(void* p, std::size_t n, const char* what) {
  expect(n, what);
  if (n > 0) std::memcpy(p, bytes_.data() + read_, n);
  read_ += n;
}

double CallMessage::get_double() {
  double x = 0;
  get_bytes(&x, sizeof x, "double");
  return x;
}

std::int64_t CallMessage::get_int64() {
  std::int64_t x = 0;
  get_bytes(&x, sizeof x, "integer");
  return x;
}

std::vector<double> CallMessage::get_doubles() {
  std::uint64_t n = 0;
  get_bytes(&n, sizeof n, "vector size");
  // (checked before the allocation; a size beyond the message's bytes fails as itself)
  expect(n <= total_of(bytes_) ? n * sizeof(double) : n, "vector");
  std::vector<double> v(static_cast<std::size_t>(n));
  get_bytes(v.data(), std::size_t(n) * sizeof(double), "vector");
  return v;
}

std::string CallMessage::get_string() {
  std::uint64_t n = 0;
  get_bytes(&n, sizeof n, "string size");
  expect(n, "string");
  std::string s(static_cast<std::size_t>(n), '\0');
  get_bytes(s.data(), std::size_t(n), "string");
  return s;
}

char* CallMessage::head() {
  if (sending_ && !sealed_) {  // the total is what was put, from now on
    const std::uint64_t total = bytes_.size();
    std::memcpy(bytes_.data() + kTotalAt, &total, sizeof total);
    sealed_ = true;
  }
  if (bytes_.size() < kHeadBytes) bytes_.resize(kHeadBytes, 0);
  return bytes_.data();
}

std::size_t CallMessage::rest_size() const {
  const std::uint64_t total = sending_ && !sealed_ ? bytes_.size() : total_of(bytes_);
  return total > kHeadBytes ? std::size_t(total - kHeadBytes) : 0;
}

char* CallMessage::rest() {
  bytes_.resize(std::max<std::size_t>(bytes_.size(), kHeadBytes + rest_size()));
  return bytes_.data() + kHeadBytes;
}

}  // namespace thinfsi::fluid_parallel
