// Case files: protobuf text format read into a schema message (proto/*.proto).
//
// An unknown key, a value of the wrong type or a syntax error is refused with the file, line,
// column and the parser's reason; range checks belong to each schema's own validation.
#pragma once

#include <stdexcept>
#include <string>

namespace google::protobuf {
class Message;
}

namespace thinfsi::common {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses `path` into `msg` (cleared first). Throws CaseError("path:line:col: reason").
void load_text_proto(const std::string& path, google::protobuf::Message& msg);

// Parses text-format `text` (named `origin` in errors) into `msg` (cleared first).
void parse_text_proto(const std::string& text, const std::string& origin,
                      google::protobuf::Message& msg);

// Applies one command-line override "a.b.c=value" (value in text-format syntax; quotes around
// strings are optional). Throws CaseError naming the key when it does not exist or the value does
// not parse. A repeated field gets the value appended.
void apply_override(google::protobuf::Message& msg, const std::string& assignment);

// The message in text format (for logs and for recording the case a run used).
std::string to_text(const google::protobuf::Message& msg);

}  // namespace thinfsi::common