// The case digest in the handshake: a service that parsed another case than the coordinator's
// refuses HELLO with CASE_MISMATCH, naming both digests and the likely cause; a side without a
// digest (a service started without a case, a coordinator that sends none) checks nothing.
#include <gtest/gtest.h>

#include "coupling/peer.hpp"
#include "fakes.hpp"

namespace thinfsi::coupling {
namespace {

using testing::FakeFluid;
using testing::FakeStructure;
using testing::quick;
using testing::ServedModel;

constexpr const char* kServiceCase = "fnv1a64:00000000000000aa";
constexpr const char* kOtherCase = "fnv1a64:00000000000000bb";

PeerOptions with_digest(const std::string& digest) {
  PeerOptions o = quick();
  o.case_digest = digest;
  return o;
}

class CaseDigest : public ::testing::Test {
 protected:
  zmq::context_t context;
  FakeFluid fluid_model;
  FakeStructure structure_model;
  ServedModel fluid_service{context, fluid_model, "inproc://fluid", kServiceCase};
  ServedModel structure_service{context, structure_model, "inproc://structure", kServiceCase};
};

TEST_F(CaseDigest, AMismatchIsRefusedNamingBothDigestsAndTheCause) {
  for (Role role : {Role::fluid, Role::structure}) {
    std::unique_ptr<Peer> peer;
    if (role == Role::fluid)
      peer = std::make_unique<FluidPeer>(context, "inproc://fluid", with_digest(kOtherCase));
    else
      peer =
          std::make_unique<StructurePeer>(context, "inproc://structure", with_digest(kOtherCase));
    try {
      peer->hello();
      FAIL() << role_name(role) << ": a case digest mismatch must be refused";
    } catch (const CouplingError& e) {
      EXPECT_EQ(e.code(), ErrorCode::case_mismatch);
      const std::string what = e.what();
      EXPECT_NE(what.find("CASE_MISMATCH"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("the coordinator runs the case with digest ") + kOtherCase),
                std::string::npos)
          << what;
      EXPECT_NE(what.find(std::string("parsed a case with digest ") + kServiceCase),
                std::string::npos)
          << what;
      EXPECT_NE(what.find("different case files or different --set options"), std::string::npos)
          << what;
    }
  }
}

TEST_F(CaseDigest, TheServiceServesOnAfterARefusalAndTakesTheRightCase) {
  FluidPeer wrong(context, "inproc://fluid", with_digest(kOtherCase));
  EXPECT_THROW(wrong.hello(), CouplingError);
  FluidPeer right(context, "inproc://fluid", with_digest(kServiceCase));
  EXPECT_EQ(right.hello().case_digest, kServiceCase);
  EXPECT_EQ(right.grid().nx, fluid_model.info().fluid->nx);
}

TEST_F(CaseDigest, ACoordinatorWithoutADigestChecksNothing) {
  StructurePeer peer(context, "inproc://structure", quick());
  EXPECT_EQ(peer.hello().case_digest, kServiceCase);
}

TEST(CaseDigestWithoutCase, AServiceWithoutACaseAcceptsAnyDigest) {
  zmq::context_t context;
  FakeFluid model;
  ServedModel service{context, model, "inproc://fluid-without-case"};
  FluidPeer peer(context, "inproc://fluid-without-case", with_digest(kOtherCase));
  EXPECT_EQ(peer.hello().case_digest, "");
}

}  // namespace
}  // namespace thinfsi::coupling
