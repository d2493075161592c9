// JSON files through nlohmann::json (common/json_file.hpp) and the checkpoint record that uses
// them (coordinator/checkpoints.hpp): NaN and infinity as null, strings escaped, every bit of a
// double kept, a damaged file refused naming the file and what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "common/json_file.hpp"
#include "coordinator/checkpoints.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("thinfsi_cli_json_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(JsonFile, WritesANanOrAnInfinityAsNull) {
  thinfsi::common::Json j;
  j["nan"] = NAN;
  j["inf"] = -INFINITY;
  j["one"] = 1.0;
  EXPECT_EQ(thinfsi::common::json_text(j),
            "{\n  \"nan\": null,\n  \"inf\": null,\n  \"one\": 1.0\n}\n");
  // And reads null back as a NaN where a double is asked for.
  EXPECT_TRUE(std::isnan(thinfsi::common::json_member<double>(j, "nan", "t")));
}

TEST(JsonFile, EscapesQuotesBackslashesAndControlCharacters) {
  thinfsi::common::Json j;
  j["path"] = "a \"b\" \\c\nd";
  EXPECT_EQ(j.dump(), R"({"path":"a \"b\" \\c\nd"})");
  EXPECT_EQ(thinfsi::common::parse_json(j.dump(), "t")["path"], "a \"b\" \\c\nd");
}

TEST(JsonFile, KeepsEveryBitOfADoubleAndTheKeysInOrder) {
  const fs::path d = scratch("bits");
  thinfsi::common::Json j;
  j["z"] = 0.1 + 0.2;
  j["a"] = std::numeric_limits<double>::denorm_min();
  j["m"] = std::int64_t{1} << 60;
  thinfsi::common::write_json_file((d / "x.json").string(), j);
  EXPECT_FALSE(fs::exists(d / "x.json.partial"));
  const thinfsi::common::Json back = thinfsi::common::read_json_file((d / "x.json").string());
  EXPECT_EQ(back["z"].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back["a"].get<double>(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back["m"].get<std::int64_t>(), std::int64_t{1} << 60);
  EXPECT_EQ(back.begin().key(), "z");
  fs::remove_all(d);
}

TEST(JsonFile, RefusesADamagedFileNamingItAndTheProblem) {
  const fs::path d = scratch("damaged");
  const std::string path = (d / "x.json").string();
  std::ofstream(path) << "{ \"prefix\": \"checkpoint_0000";
  const std::string e = error_of([&] { thinfsi::common::read_json_file(path); });
  EXPECT_EQ(e.rfind(path + ": not valid JSON (", 0), 0u) << e;
  EXPECT_EQ(error_of([&] { thinfsi::common::read_json_file((d / "none.json").string()); }),
            (d / "none.json").string() + ": cannot open");
  const thinfsi::common::Json j =
      thinfsi::common::parse_json(R"({"steps": 1.5, "name": 3})", "f.json");
  EXPECT_EQ(error_of([&] { thinfsi::common::json_member<long>(j, "steps", "f.json"); }),
            "f.json: 'steps' is 1.5, not a whole number");
  EXPECT_EQ(error_of([&] { thinfsi::common::json_member<std::string>(j, "name", "f.json"); }),
            "f.json: 'name' is 3, not a string");
  EXPECT_EQ(error_of([&] { thinfsi::common::json_member<double>(j, "time", "f.json"); }),
            "f.json: no 'time'");
  fs::remove_all(d);
}

TEST(CheckpointRecord, ReadsBackWhatItWrote) {
  const fs::path d = scratch("record");
  thinfsi::coordinator::CheckpointRecord r;
  r.prefix = "checkpoint_00000012";
  r.phase = "coupled";
  r.held_steps = 7, r.steps = 12, r.output_index = 3, r.history_lines = 20;
  r.held_time = 1.0 / 3.0, r.time = 2e-4 / 7.0, r.middle0_x = -0.1, r.middle0_y = 1e-300;
  thinfsi::coordinator::write_record(d.string(), r);
  const auto back = thinfsi::coordinator::read_record(d.string());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->prefix, r.prefix);
  EXPECT_EQ(back->phase, r.phase);
  EXPECT_EQ(back->held_steps, 7);
  EXPECT_EQ(back->steps, 12);
  EXPECT_EQ(back->output_index, 3);
  EXPECT_EQ(back->history_lines, 20);
  EXPECT_EQ(back->held_time, r.held_time);
  EXPECT_EQ(back->time, r.time);
  EXPECT_EQ(back->middle0_x, r.middle0_x);
  EXPECT_EQ(back->middle0_y, r.middle0_y);
  fs::remove_all(d);
}

TEST(CheckpointRecord, ADamagedRecordIsRefusedNamingTheFileAndTheField) {
  const fs::path d = scratch("record_damaged");
  const std::string path = (d / "checkpoint.json").string();
  std::ofstream(path) << R"({"prefix": "checkpoint_1", "phase": "held", "held_steps": "x"})";
  const std::string e = error_of([&] { thinfsi::coordinator::read_record(d.string()); });
  EXPECT_EQ(e, path +
                   ": 'held_steps' is \"x\", not a whole number; the checkpoint record is "
                   "damaged (start the run over with --overwrite)");
  std::ofstream(path) << "not json";
  EXPECT_NE(error_of([&] {
              thinfsi::coordinator::read_record(d.string());
            }).find(path + ": not valid JSON"),
            std::string::npos);
  EXPECT_FALSE(thinfsi::coordinator::read_record((d / "elsewhere").string()));
  fs::remove_all(d);
}

}  // namespace
