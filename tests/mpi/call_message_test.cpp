// The call messages rank 0 broadcasts to the other fluid ranks (fluid_service/parallel/
// call_message.hpp): what is put comes out, in order and bit for bit, whether it fits in the
// first broadcast or needs a second; a read past what was sent is an error, not garbage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "call_message.hpp"

namespace thinfsi::fluid_parallel {
namespace {

// The two broadcasts, as the followers see them: the head's bytes, then the rest's.
CallMessage delivered(CallMessage& sent) {
  CallMessage got;
  std::memcpy(got.head(), sent.head(), CallMessage::kHeadBytes);
  EXPECT_EQ(got.rest_size(), sent.rest_size());
  if (got.rest_size() > 0) std::memcpy(got.rest(), sent.rest(), sent.rest_size());
  return got;
}

// The largest call of a step, SET_INTERFACE with its pressure query, for the flexible case's rod
// of 50 elements: 101 points (its nodes and midpoints) and 2 quadrature points an element.
TEST(CallMessage, TheArgumentsOfAStepCallFitInOneBroadcast) {
  CallMessage m(3);
  const std::vector<double> pairs(2 * 101, 0.25), quadrature(2 * 100, -1.5), offsets(100, 5e-4);
  m.put(pairs), m.put(pairs), m.put(0.003), m.put(std::int64_t{1});              // the geometry
  m.put(quadrature), m.put(quadrature), m.put(offsets), m.put(std::int64_t{1});  // the query
  EXPECT_EQ(m.rest_size(), 0u);
  CallMessage got = delivered(m);
  EXPECT_EQ(got.call(), 3);
  EXPECT_EQ(got.get_doubles(), pairs);
  EXPECT_EQ(got.get_doubles(), pairs);
  EXPECT_EQ(got.get_double(), 0.003);
  EXPECT_EQ(got.get_int64(), 1);
  EXPECT_EQ(got.get_doubles(), quadrature);
  EXPECT_EQ(got.get_doubles(), quadrature);
  EXPECT_EQ(got.get_doubles(), offsets);
  EXPECT_EQ(got.get_int64(), 1);
}

TEST(CallMessage, ArgumentsBeyondTheHeadComeInTheSecondBroadcastBitForBit) {
  CallMessage m(7);
  std::vector<double> many(5000);
  for (std::size_t k = 0; k < many.size(); ++k)
    many[k] = std::sin(double(k)) * 1e-300;  // (subnormals and signs: bits, not values)
  many[17] = -0.0, many[18] = std::numeric_limits<double>::infinity();
  m.put(std::string("out_00001")), m.put(many), m.put(-2.5);
  EXPECT_GT(m.rest_size(), 0u);
  CallMessage got = delivered(m);
  EXPECT_EQ(got.call(), 7);
  EXPECT_EQ(got.get_string(), "out_00001");
  const std::vector<double> back = got.get_doubles();
  ASSERT_EQ(back.size(), many.size());
  EXPECT_EQ(std::memcmp(back.data(), many.data(), many.size() * sizeof(double)), 0);
  EXPECT_EQ(got.get_double(), -2.5);
}

TEST(CallMessage, AReadPastTheArgumentsIsAnErrorNamingTheCall) {
  CallMessage m(2);
  m.put(1.0);
  CallMessage got = delivered(m);
  EXPECT_EQ(got.get_double(), 1.0);
  try {
    got.get_double();
    FAIL() << "a read past the end must throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("call 2 has no double"), std::string::npos) << e.what();
  }
  CallMessage empty(5);
  CallMessage none = delivered(empty);
  EXPECT_THROW(none.get_doubles(), std::logic_error);
  EXPECT_THROW(none.get_string(), std::logic_error);
}

TEST(CallMessage, NothingIsPutIntoAMessageOnceSent) {
  CallMessage m(1);
  m.put(1.0);
  m.head();
  EXPECT_THROW(m.put(2.0), std::logic_error);
}

}  // namespace
}  // namespace thinfsi::fluid_parallel
