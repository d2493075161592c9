// The digest of a case: what the coordinator and the services compare in the handshake, and what
// a run folder's summary.json records (docs/protocol.md, "The case digest").
//
// The digest is 64-bit FNV-1a over the message's deterministic binary serialization (protobuf's
// SerializationDeterministic: fields in number order, maps sorted), written "fnv1a64:" and 16 hex
// digits. Two parses of the same merged case give the same digest, whether from the original file
// with --set options or from the case.textproto a run wrote; any change of a value changes it
// (up to an accidental collision, 2^-64 per pair: it guards against mistakes, not tampering).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace google::protobuf {
class Message;
}

namespace thinfsi::common {

// 64-bit FNV-1a of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
std::uint64_t fnv1a64(std::string_view bytes);

// "fnv1a64:" + 16 lower-case hex digits of fnv1a64(deterministic serialization of msg).
std::string case_digest(const google::protobuf::Message& msg);

}  // namespace thinfsi::common