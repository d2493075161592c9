// The codec: Message <-> bytes of one serialized thinfsi.coupling.Envelope. This is the only
// translation unit of the project that includes the generated coupling.pb.h.
#pragma once

#include <string>
#include <string_view>

#include "coupling/messages.hpp"

namespace thinfsi::coupling {

// Serializes a message (its version field as given, so tests can forge other versions).
std::string encode(const Message& message);

// Parses and checks one envelope. Throws MalformedMessage for bytes that are not an envelope or
// carry no body, and CouplingError(INVALID_ARGUMENT) for inconsistent arrays (odd length of a
// 2D array, per-point arrays of different lengths). Never crashes on any input.
Message decode(std::string_view bytes);

}  // namespace thinfsi::coupling
