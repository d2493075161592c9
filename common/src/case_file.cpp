#include "common/case_file.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace thinfsi::common {
namespace {

namespace pb = google::protobuf;

class Collector : public pb::io::ErrorCollector {
 public:
  Collector(std::string origin, const std::string& text) : origin_(std::move(origin)) {
    std::string line;
    for (char ch : text) {
      if (ch == '\n') {
        lines_.push_back(line);
        line.clear();
      } else {
        line += ch;
      }
    }
    lines_.push_back(line);
  }
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    add(line, column, message, "error");
  }
  void AddWarning(int line, pb::io::ColumnNumber column, const std::string& message) override {
    add(line, column, message, "warning");
  }
  const std::string& text() const { return text_; }
  bool any() const { return !text_.empty(); }

 private:
  void add(int line, pb::io::ColumnNumber column, const std::string& message, const char* kind) {
    if (!text_.empty()) text_ += "\n";
    text_ += origin_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
             kind + ": " + message;
    // Show the offending line with a caret under the column, so the key is in plain sight.
    if (line >= 0 && std::size_t(line) < lines_.size()) {
      text_ += "\n    " + lines_[std::size_t(line)] + "\n    ";
      text_.append(std::size_t(std::max(column, 0)), ' ');
      text_ += "^";
    }
  }
  std::string origin_, text_;
  std::vector<std::string> lines_;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  return parts;
}

}  // namespace

void parse_text_proto(const std::string& text, const std::string& origin, pb::Message& msg) {
  msg.Clear();
  Collector errors(origin, text);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  const bool ok = parser.ParseFromString(text, &msg);
  if (!ok || errors.any())
    throw CaseError(errors.any()
                        ? errors.text()
                        : origin + ": could not be parsed as " + msg.GetDescriptor()->full_name());
}

void load_text_proto(const std::string& path, pb::Message& msg) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw CaseError(path + ": is a folder, not a case file; give a .textproto file, e.g. " +
                    "cases/plate_18.textproto");
  std::ifstream in(path);
  if (!in)
    throw CaseError(path + ": cannot open the case file (does it exist and is it readable?)");
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw CaseError(path + ": cannot read the case file");
  parse_text_proto(buf.str(), path, msg);
  // No case of any schema is complete with every key at its default: an empty file (or one of
  // comments only) would otherwise be refused for the first key some check happens to look at.
  if (msg.ByteSizeLong() == 0)
    throw CaseError(path + ": the case file sets no keys (it is empty or holds only comments); " +
                    "see cases/*.textproto for complete cases");
}

void apply_override(pb::Message& msg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError("override '" + assignment + "': expected key=value, e.g. grid.nx=200");
  const std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  const std::vector<std::string> path = split(key, '.');
  // Walk the descriptors to check the key and find the leaf's type.
  const pb::Descriptor* d = msg.GetDescriptor();
  std::string text, closing;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const pb::FieldDescriptor* f = d->FindFieldByName(path[k]);
    if (!f) {
      std::string fields;
      for (int n = 0; n < d->field_count(); ++n)
        fields += (n ? ", " : "") + d->field(n)->name();
      throw CaseError("override '" + assignment + "': '" + path[k] + "' is not a field of " +
                      d->name() + " (its fields: " + fields + ")");
    }
    const bool last = k + 1 == path.size();
    if (!last) {
      if (f->type() != pb::FieldDescriptor::TYPE_MESSAGE || f->is_repeated())
        throw CaseError("override '" + assignment + "': '" + path[k] +
                        "' is not a single message, so it has no sub-keys");
      text += f->name() + " { ";
      closing += " }";
      d = f->message_type();
      continue;
    }
    if (f->type() == pb::FieldDescriptor::TYPE_STRING && (value.empty() || value.front() != '"'))
      value = "\"" + value + "\"";
    text += f->name() + ": " + value;
  }
  text += closing;
  Collector errors("override '" + assignment + "'", text);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.MergeFromString(text, &msg) || errors.any())
    throw CaseError(errors.any() ? errors.text() : "override '" + assignment + "' did not parse");
}

std::string to_text(const pb::Message& msg) {
  std::string out;
  pb::TextFormat::PrintToString(msg, &out);
  return out;
}

}  // namespace thinfsi::common