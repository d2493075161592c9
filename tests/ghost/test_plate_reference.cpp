// The plate driver against its exact reference in every orientation: the rod given from the
// trailing edge, a nose-down plate (negative lift) and an angle past detachment (no reference;
// the run still completes); the time means of a run that does not settle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ghost/plate.hpp"

namespace {

thinfsi::ghost::PlateSetup short_run(double alpha) {
  thinfsi::ghost::PlateSetup s;
  s.alpha_deg = alpha, s.threads = 1;
  s.max_time = 0.4, s.min_time = 0.4, s.tol = 0;
  return s;
}

}  // namespace

// The same plate with its nodes in the other order: the windward face is then the rod's + face;
// the flow and the figures are those of the forward rod.
TEST(PlateOrientation, ReversedNodesGiveTheSameLift) {
  thinfsi::ghost::PlateSetup s = short_run(10);
  const thinfsi::ghost::PlateResult a = thinfsi::ghost::run_plate(s);
  s.reverse_nodes = true;
  const thinfsi::ghost::PlateResult b = thinfsi::ghost::run_plate(s);
  EXPECT_EQ(a.exact.windward_face, -1);
  EXPECT_EQ(b.exact.windward_face, 1);
  EXPECT_EQ(a.lift_exact, b.lift_exact);
  EXPECT_NEAR(b.lift, a.lift, 1e-9 * a.lift);
  EXPECT_NEAR(b.p_windward, a.p_windward, 1e-9);
  EXPECT_NEAR(b.p_leeward, a.p_leeward, 1e-9);
  EXPECT_LT(b.lift_error_pct, 5.0);
}

// Nose down by 10 degrees on [0, 1.7] x [0, 1]: the mirror image about y = 0.5 of the nose-up
// run on the same (symmetric) grid. Negative lift, the windward face above.
TEST(PlateOrientation, NoseDownIsTheMirrorImage) {
  const thinfsi::ghost::PlateResult up = thinfsi::ghost::run_plate(short_run(10));
  const thinfsi::ghost::PlateResult down = thinfsi::ghost::run_plate(short_run(-10));
  EXPECT_EQ(down.exact.windward_face, 1);
  EXPECT_TRUE(down.exact_start);
  EXPECT_NEAR(down.lift_exact, -up.lift_exact, 1e-14);
  EXPECT_LT(down.lift, -0.7);
  EXPECT_NEAR(down.lift, -up.lift, 1e-9);
  EXPECT_NEAR(down.lift_error_pct, up.lift_error_pct, 1e-6);
  EXPECT_NEAR(down.p_windward, up.p_windward, 1e-9);
  EXPECT_NEAR(down.p_windward / down.exact.p_windward, 1.0, 0.01);
}

// 25 degrees at Mach 1.8 is past the detachment angle (19.2): no exact reference, a start from
// the free stream, NaN for the exact values; the run itself completes.
TEST(PlateOrientation, PastDetachmentTheRunCompletesWithoutReference) {
  thinfsi::ghost::PlateSetup s = short_run(25);
  s.max_time = s.min_time = 0.2;
  const thinfsi::ghost::PlateResult r = thinfsi::ghost::run_plate(s);
  EXPECT_FALSE(r.exact.attached);
  EXPECT_FALSE(r.exact_start);
  EXPECT_TRUE(std::isnan(r.lift_exact));
  EXPECT_TRUE(std::isnan(r.lift_error_pct));
  EXPECT_NEAR(r.time, 0.2, 1e-9);
  EXPECT_GT(r.lift, 0.5);  // the stream pushes the nose-up plate up
  EXPECT_TRUE(std::isfinite(r.lift));
}

// The plate turned with its stream (PlateSetup::aligned): along the grid line y = 0.5, the stream
// at 15 degrees. The same exact reference, turned; the lift within 0.1 % of it at Mach 3 on
// 85 x 50 (the plate across the grid: 0.34 %, docs/validation.md), and the nose-down plate its
// mirror image.
TEST(PlateOrientation, TheAlignedPlateIsTheSamePlate) {
  thinfsi::ghost::PlateSetup s = short_run(15);
  s.mach = 3, s.ghost_order = 2, s.max_time = s.min_time = 4;
  s.aligned = true;
  const thinfsi::ghost::PlateResult up = thinfsi::ghost::run_plate(s);
  const thinfsi::ghost::Rod rod = thinfsi::ghost::plate_rod(s);
  EXPECT_EQ(rod.points[0].y, rod.points[1].y);
  EXPECT_NEAR(rod.points[1].x - rod.points[0].x, 1 / std::cos(15 * std::numbers::pi / 180), 1e-14);
  EXPECT_TRUE(up.exact_start);
  EXPECT_NEAR(up.lift_exact, 1.823892, 1e-6);
  EXPECT_LT(up.lift_error_pct, 0.1);
  EXPECT_NEAR(up.p_windward / up.exact.p_windward, 1.0, 1e-3);
  EXPECT_NEAR(up.p_leeward / up.exact.p_leeward, 1.0, 3e-3);
  s.alpha_deg = -15;
  const thinfsi::ghost::PlateResult down = thinfsi::ghost::run_plate(s);
  EXPECT_NEAR(down.lift, -up.lift, 1e-9);
}

// The time means of PlateSetup::average_from are over the same checks as the histories, from
// that time on: the mean lift and plateaus are the means of the histories there, and the mean
// face pressures give the mean plateau (the plateau is linear in them). None without it.
TEST(PlateTimeMeans, AreTheMeansOfTheChecksFromTheGivenTime) {
  thinfsi::ghost::PlateSetup s = short_run(15);
  s.mach = 3, s.ghost_order = 2, s.max_time = s.min_time = 1.0;
  const thinfsi::ghost::PlateResult none = thinfsi::ghost::run_plate(s);
  EXPECT_EQ(none.averaged_checks, 0);
  EXPECT_TRUE(std::isnan(none.lift_mean));
  EXPECT_TRUE(none.face_mean_p_windward.empty());
  s.average_from = 0.5;
  const thinfsi::ghost::PlateResult r = thinfsi::ghost::run_plate(s);
  EXPECT_EQ(r.lift, none.lift);  // averaging does not touch the run
  double lift = 0, pw = 0, pl = 0;
  int n = 0;
  for (std::size_t k = 0; k < r.lift_history.size(); ++k)
    if (r.lift_history_t[k] >= 0.5 - 1e-12)
      ++n, lift += r.lift_history[k], pw += r.windward_history[k], pl += r.leeward_history[k];
  ASSERT_EQ(r.averaged_checks, n);
  EXPECT_EQ(n, 11);  // t = 0.5, 0.55, ..., 1.0
  EXPECT_NEAR(r.lift_mean, lift / n, 1e-12);
  EXPECT_NEAR(r.p_windward_mean, pw / n, 1e-12);
  EXPECT_NEAR(r.p_leeward_mean, pl / n, 1e-12);
  EXPECT_GT(std::abs(r.lift_mean - r.lift), 1e-7);  // the lift still moves: a real mean
  ASSERT_EQ(r.face_mean_p_windward.size(), r.face_s.size());
  double mw = 0, ml = 0;
  int m = 0;
  for (std::size_t i = 0; i < r.face_s.size(); ++i)
    if (r.face_s[i] > 0.25 && r.face_s[i] < 0.75)
      ++m, mw += r.face_mean_p_windward[i], ml += r.face_mean_p_leeward[i];
  EXPECT_NEAR(mw / m, r.p_windward_mean, 1e-10);
  EXPECT_NEAR(ml / m, r.p_leeward_mean, 1e-10);
  EXPECT_EQ(r.face_mean_sample_leeward.size(), r.face_s.size());
}
