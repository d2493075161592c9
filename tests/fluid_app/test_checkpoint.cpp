// A run stopped at a checkpoint and resumed ends bitwise identical to one that ran straight.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "checkpoint.hpp"

namespace {

using namespace thinfsi::fluid;

std::unique_ptr<Solver> make() {
  const SideBc out{BcKind::kOutflow, {}};
  Boundaries bc{{BcKind::kInflow, {1.0, 2.0, 0.3, 1.0}}, out, {BcKind::kWall, {}}, out};
  auto s = std::make_unique<Solver>(Grid{48, 32, 0.0, 0.0, 1.0 / 48, 1.0 / 32}, Gas{1.4}, bc,
                                    SolverOptions{flux_kind<HllcFlux>, 0.6});
  s->set_initial([](double x, double y) {
    return Primitive{1.0 + 0.5 * std::exp(-30 * ((x - .5) * (x - .5) + (y - .5) * (y - .5))), 0.0,
                     0.0, 1.0};
  });
  return s;
}

TEST(Checkpoint, RestartIsBitwiseIdenticalToARunStraightThrough) {
  const std::string path = (std::filesystem::temp_directory_path() / "thinfsi_ckpt.h5").string();
  auto straight = make();
  for (int k = 0; k < 30; ++k)
    straight->step(straight->stable_dt());

  auto first = make();
  for (int k = 0; k < 12; ++k)
    first->step(first->stable_dt());
  thinfsi::fluid_app::write_checkpoint(*first, path);
  auto resumed = make();
  thinfsi::fluid_app::read_checkpoint(*resumed, path);
  EXPECT_EQ(resumed->steps(), 12);
  EXPECT_EQ(resumed->time(), first->time());
  for (int k = 12; k < 30; ++k)
    resumed->step(resumed->stable_dt());

  EXPECT_EQ(resumed->time(), straight->time());
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 48; ++i) {
      const Conserved a = straight->state().cons(i, j), b = resumed->state().cons(i, j);
      ASSERT_EQ(a.rho, b.rho);
      ASSERT_EQ(a.mu, b.mu);
      ASSERT_EQ(a.mv, b.mv);
      ASSERT_EQ(a.E, b.E);
    }
  std::filesystem::remove(path);
}

TEST(Checkpoint, RefusesACheckpointOfAnotherGrid) {
  const std::string path = (std::filesystem::temp_directory_path() / "thinfsi_ckpt2.h5").string();
  auto a = make();
  thinfsi::fluid_app::write_checkpoint(*a, path);
  const SideBc out{BcKind::kOutflow, {}};
  Solver other({40, 32, 0.0, 0.0, 1.0 / 48, 1.0 / 32}, Gas{1.4}, {out, out, out, out}, {});
  try {
    thinfsi::fluid_app::read_checkpoint(other, path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("grid size differs"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
