// The checks every case shares (common/case_checks.hpp), the case file's own refusals, a damaged
// checkpoint record, and a loopback endpoint by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <zmq.hpp>

#include <filesystem>
#include <fstream>
#include <limits>

#include "common/case_checks.hpp"
#include "common/case_file.hpp"
#include "coordinator/checkpoints.hpp"
#include "coupled_case.pb.h"
#include "coupling/transport.hpp"

namespace {

namespace fs = std::filesystem;
const double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::numeric_limits<double>::quiet_NaN();

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("thinfsi_inputs_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(NonFinite, NamesTheKeyPathOfEveryInfOrNan) {
  thinfsi::CoupledCase c;
  c.mutable_grid()->set_lx(kInf);
  c.mutable_grid()->mutable_origin()->set_x(kNan);
  c.mutable_grid()->set_ly(2.0);
  auto* poly = c.mutable_structure()->mutable_geometry()->mutable_polyline();
  poly->add_points()->set_x(1.0);
  poly->add_points()->set_y(-kInf);
  const std::vector<std::string> bad = thinfsi::common::non_finite_fields(c);
  ASSERT_EQ(bad.size(), 3u);
  EXPECT_EQ(bad[0], "grid.origin.x = nan");
  EXPECT_EQ(bad[1], "grid.lx = inf");
  EXPECT_EQ(bad[2], "structure.geometry.polyline.points[1].y = -inf");
}

TEST(NonFinite, AFiniteCaseHasNone) {
  thinfsi::CoupledCase c;
  c.set_end_time(1e300);
  c.mutable_gas()->set_gamma(1.4);
  EXPECT_TRUE(thinfsi::common::non_finite_fields(c).empty());
  EXPECT_NO_THROW(thinfsi::common::require_finite(c, "case.textproto"));
}

TEST(NonFinite, TheErrorNamesFileKeyValueAndRule) {
  thinfsi::CoupledCase c;
  c.set_end_time(kInf);
  const std::string e =
      error_of([&] { thinfsi::common::require_finite(c, "case.textproto", "x."); });
  EXPECT_EQ(e,
            "case.textproto: invalid case:\n  x.end_time = inf: must be a finite number (inf and "
            "nan are not values)");
}

TEST(Memory, BytesInDecimalUnits) {
  EXPECT_EQ(thinfsi::common::format_bytes(12), "12 B");
  EXPECT_EQ(thinfsi::common::format_bytes(1.5e9), "1.5 GB");
  EXPECT_EQ(thinfsi::common::format_bytes(2.0e14), "200 TB");
}

TEST(Memory, MoreThanAvailableIsRefusedWithEachPart) {
  const std::vector<thinfsi::common::MemoryPart> parts{{"fluid: a", 1.5e9}, {"rod: b", 0.5e9}};
  const std::string e =
      error_of([&] { thinfsi::common::require_memory(parts, 1.0e9, "c.textproto"); });
  EXPECT_NE(e.find("c.textproto: the case needs about 2 GB of memory and there is 1 GB available"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("\n  fluid: a: 1.5 GB"), std::string::npos) << e;
  EXPECT_NE(e.find("\n  rod: b: 500 MB"), std::string::npos) << e;
  EXPECT_NO_THROW(thinfsi::common::require_memory(parts, 2.0e9, "c.textproto"));
  EXPECT_NO_THROW(thinfsi::common::require_memory(parts, std::nullopt, "c.textproto"));
}

TEST(Memory, TheSystemSaysHowMuchThereIs) {
  const std::optional<double> available = thinfsi::common::available_memory_bytes();
  ASSERT_TRUE(available.has_value());
  EXPECT_GT(*available, 1e6);
}

TEST(CaseFile, AFolderIsNotACase) {
  const fs::path d = scratch("folder");
  thinfsi::CoupledCase c;
  const std::string e = error_of([&] { thinfsi::common::load_text_proto(d.string(), c); });
  EXPECT_EQ(e, d.string() +
                   ": is a folder, not a case file; give a .textproto file, e.g. "
                   "cases/plate_18.textproto");
}

TEST(CaseFile, AnEmptyFileOrOneOfCommentsOnlyIsNotACase) {
  const fs::path d = scratch("empty");
  for (const std::string text : {"", "# nothing but a comment\n\n"}) {
    std::ofstream(d / "case.textproto") << text;
    thinfsi::CoupledCase c;
    const std::string e =
        error_of([&] { thinfsi::common::load_text_proto((d / "case.textproto").string(), c); });
    EXPECT_EQ(e, (d / "case.textproto").string() +
                     ": the case file sets no keys (it is empty or holds only comments); see "
                     "cases/*.textproto for complete cases");
  }
}

TEST(Checkpoint, AnOutOfRangeValueNamesTheFile) {
  const fs::path d = scratch("checkpoint");
  std::ofstream(d / "checkpoint.json")
      << "{\n  \"prefix\": \"checkpoint_000001\",\n  \"phase\": \"coupled\",\n"
         "  \"held_steps\": 0,\n  \"held_time\": 0,\n  \"steps\": 99999999999999999999999,\n"
         "  \"time\": 0,\n  \"output_index\": 0,\n  \"history_lines\": 0,\n"
         "  \"middle0_x\": 0,\n  \"middle0_y\": 0\n}\n";
  const std::string e = error_of([&] { thinfsi::coordinator::read_record(d.string()); });
  EXPECT_EQ(e.rfind((d / "checkpoint.json").string() + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("damaged"), std::string::npos) << e;
}

TEST(Endpoint, LocalhostBindsTheLoopback) {
  zmq::context_t context;
  thinfsi::coupling::ServerSocket server(context, "tcp://localhost:*");
  const std::string bound = server.endpoint();
  EXPECT_EQ(bound.rfind("tcp://127.0.0.1:", 0), 0u) << bound;
  // A client reaches it on the loopback address it reports (the name "localhost" itself resolves
  // only where /etc/hosts says so, which a minimal root need not).
  zmq::socket_t client(context, zmq::socket_type::req);
  client.set(zmq::sockopt::linger, 0);
  client.connect(bound);
  client.send(zmq::str_buffer("ping"), zmq::send_flags::none);
  const std::optional<thinfsi::coupling::Incoming> in =
      server.receive(thinfsi::coupling::Duration{5000});
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(in->bytes, "ping");
}

}  // namespace
