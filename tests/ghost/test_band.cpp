// Narrow band: distances and pseudo-signs against brute force, linear cost, same-side tests.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ghost/band.hpp"

namespace {

thinfsi::fluid::Grid unit_grid(int n) {
  thinfsi::fluid::Grid g;
  g.nx = g.ny = n, g.dx = g.dy = 1.0 / n;
  return g;
}
thinfsi::fluid::Extent extent_of(const thinfsi::fluid::Grid& g) {
  return {g.nx, g.ny, thinfsi::fluid::kHalo};
}

thinfsi::ghost::Rod bent_rod() {
  thinfsi::ghost::Rod r;
  r.points = {{0.2, 0.3}, {0.45, 0.55}, {0.7, 0.5}, {0.8, 0.8}};
  r.thickness = 0.013;
  return r;
}

}  // namespace

TEST(Band, DistanceAndSignMatchBruteForce) {
  const thinfsi::fluid::Grid g = unit_grid(64);
  const thinfsi::fluid::Extent e = extent_of(g);
  const thinfsi::ghost::Rod rod = bent_rod();
  thinfsi::ghost::Band band;
  band.build(g, e, rod, 4.0);
  int inside = 0;
  for (int j = -e.ng; j < g.ny + e.ng; ++j)
    for (int i = -e.ng; i < g.nx + e.ng; ++i) {
      const thinfsi::ghost::Vec2 p{g.xc(i), g.yc(j)};
      double best = std::numeric_limits<double>::max();
      std::size_t kb = 0;
      for (std::size_t k = 0; k < rod.segments(); ++k) {
        const double s = thinfsi::ghost::closest_parameter(p, rod.points[k], rod.points[k + 1]);
        const double d = thinfsi::ghost::norm(p - rod.point_at(k, s));
        if (d < best) best = d, kb = k;
      }
      const int b = band.find(i, j);
      if (best <= band.radius()) {
        ASSERT_GE(b, 0) << i << ' ' << j;
        const thinfsi::ghost::BandCell& c = band.cells()[std::size_t(b)];
        EXPECT_NEAR(c.dist, best, 1e-14);
        EXPECT_NEAR(c.phi, best - 0.5 * rod.thickness, 1e-14);
        const thinfsi::ghost::Vec2 cp = rod.point_at(
            kb, thinfsi::ghost::closest_parameter(p, rod.points[kb], rod.points[kb + 1]));
        const int sign = thinfsi::ghost::dot(p - cp, rod.normal(kb)) >= 0 ? 1 : -1;  // eq. (25)
        if (std::abs(thinfsi::ghost::dot(p - cp, rod.normal(kb))) > 1e-12) {
          EXPECT_EQ(c.sign, sign);
        }
        ++inside;
      } else {
        EXPECT_EQ(b, -1) << i << ' ' << j;
      }
    }
  EXPECT_EQ(std::size_t(inside), band.size());
}

TEST(Band, CostIsLinearInBandCells) {
  // a long diagonal segment: its bounding box holds ~n^2 cells, the band ~n
  for (int n : {64, 256, 1024}) {
    const thinfsi::fluid::Grid g = unit_grid(n);
    thinfsi::ghost::Rod rod;
    rod.points = {{0.05, 0.1}, {0.95, 0.9}};
    thinfsi::ghost::Band band;
    band.build(g, extent_of(g), rod, 4.0);
    EXPECT_LT(double(band.visited()), 2.0 * double(band.size())) << n;
    EXPECT_LT(double(band.size()), 12.0 * n) << n;
  }
}

TEST(Band, RebuildResetsOnlyTheOldBand) {
  const thinfsi::fluid::Grid g = unit_grid(50);
  thinfsi::ghost::Rod rod;
  rod.points = {{0.2, 0.5}, {0.8, 0.5}};
  thinfsi::ghost::Band band;
  band.build(g, extent_of(g), rod, 3.0);
  rod = thinfsi::ghost::translated(rod, {0.0, 0.3});
  band.build(g, extent_of(g), rod, 3.0);
  EXPECT_EQ(band.find(25, 25), -1);
  EXPECT_GE(band.find(25, 40), 0);
}

TEST(Band, SameSideAroundTheTips) {
  const thinfsi::fluid::Grid g = unit_grid(40);  // h = 0.025
  thinfsi::ghost::Rod rod;
  rod.points = {{0.3, 0.5}, {0.7, 0.5}};  // n = +y: + above
  rod.thickness = 0.01;
  thinfsi::ghost::Band band;
  band.build(g, extent_of(g), rod, 4.0);
  // centres y = 0.4875 (j = 19) and 0.5125 (j = 20); x = 0.5125 (i = 20)
  const thinfsi::ghost::BandCell& above = band.cells()[std::size_t(band.find(20, 20))];
  const thinfsi::ghost::BandCell& below = band.cells()[std::size_t(band.find(20, 19))];
  EXPECT_EQ(above.sign, 1);
  EXPECT_EQ(below.sign, -1);
  EXPECT_FALSE(band.same_side(20, 20, 20, 19));  // across the plate
  EXPECT_FALSE(band.same_side(20, 21, 20, 18));
  EXPECT_TRUE(band.same_side(20, 20, 22, 20));  // along one face
  // past the trailing tip (x = 0.7): i = 28 has x = 0.7125, beyond it; opposite pseudo-signs,
  // but nothing separates them: the flow passes around the tip
  const thinfsi::ghost::BandCell& pa = band.cells()[std::size_t(band.find(28, 20))];
  const thinfsi::ghost::BandCell& pb = band.cells()[std::size_t(band.find(28, 19))];
  EXPECT_EQ(pa.sign, 1);
  EXPECT_EQ(pb.sign, -1);
  EXPECT_TRUE(band.same_side(28, 20, 28, 19));
  EXPECT_TRUE(band.same_side(28, 21, 28, 18));
  // just inside the tip they are separated
  EXPECT_FALSE(band.same_side(27, 20, 27, 19));
  // a stencil line that clips the rounded tip of the thickened rod is blocked
  EXPECT_TRUE(band.crosses({0.69, 0.503}, {0.75, 0.503}));
  EXPECT_FALSE(band.crosses({0.71, 0.52}, {0.71, 0.48}));
}

TEST(Band, CoveredCellsLieInsideTheThickness) {
  const thinfsi::fluid::Grid g = unit_grid(40);
  thinfsi::ghost::Rod rod;
  rod.points = {{0.3, 0.5125}, {0.7, 0.5125}};  // through the centres of row 20
  rod.thickness = 0.02;
  thinfsi::ghost::Band band;
  band.build(g, extent_of(g), rod, 4.0);
  EXPECT_TRUE(band.cells()[std::size_t(band.find(20, 20))].covered());
  EXPECT_FALSE(band.cells()[std::size_t(band.find(20, 21))].covered());
  EXPECT_FALSE(band.same_side(20, 21, 20, 20));  // a covered cell is never on a side
}

TEST(Band, RejectsBadRods) {
  thinfsi::ghost::Rod rod;
  rod.points = {{0.3, 0.5}};
  EXPECT_THROW(rod.check(), std::invalid_argument);
  rod.points = {{0.3, 0.5}, {0.3, 0.5}};
  EXPECT_THROW(rod.check(), std::invalid_argument);
  rod.points = {{0.3, 0.5}, {0.4, 0.5}};
  rod.velocity = {{0, 0}};
  EXPECT_THROW(rod.check(), std::invalid_argument);
}
