// The errors of the coupling layer. Every one carries a structured ErrorInfo (the same that
// travels in an Error reply), so callers and tests can look at the code, the origin and the
// expected/received kinds instead of parsing text.
#pragma once

#include <stdexcept>
#include <string>

#include "coupling/messages.hpp"

namespace thinfsi::coupling {

// Base of every coupling failure. what() is a full sentence naming the peer.
class CouplingError : public std::runtime_error {
 public:
  explicit CouplingError(ErrorInfo info);
  const ErrorInfo& info() const noexcept { return info_; }
  ErrorCode code() const noexcept { return info_.code; }

 private:
  ErrorInfo info_;
};

// A message of the wrong kind (or a reply of the wrong kind).
class ProtocolViolation : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

// The peers speak different protocol versions, or have different roles than expected.
class VersionMismatch : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

// No reply within the deadline, or the connection dropped (code timeout or peer_gone).
class PeerUnavailable : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

// Bytes that do not decode as an envelope.
class MalformedMessage : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

// A model refuses a request (wrong sizes, unsupported request); serve() turns it into an Error
// reply with the given code. Models may also throw any std::exception (-> MODEL_FAILURE).
class ModelError : public CouplingError {
 public:
  ModelError(ErrorCode code, const std::string& message);
};

// The sentence for an ErrorInfo: "[origin] CODE: message (expected X, received Y)".
std::string describe(const ErrorInfo& info);

// The message of a CASE_MISMATCH: both digests, the likely cause and the fix. `service` names the
// service ("fluid 'name'").
std::string case_mismatch_message(const std::string& coordinator_digest, const std::string& service,
                                  const std::string& service_digest);

// Throws the exception class that matches info.code.
[[noreturn]] void throw_error(ErrorInfo info);

}  // namespace thinfsi::coupling
