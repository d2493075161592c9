// A ghost fluid kept for one block of the grid builds its band in a window around the block only
// (GhostFluid::place): its ghost values near the block, its corrected residuals, its face
// pressures and the cells a move repairs in the block must be the same bits as the whole band's,
// for rods that cross block boundaries along x and y, bend, and leave the domain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"

namespace {

using thinfsi::fluid::Field4;
using thinfsi::fluid::Primitive;
using thinfsi::ghost::CellBox;
using thinfsi::ghost::GhostFluid;
using thinfsi::ghost::Rod;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Primitive& a, const Primitive& b) {
  return same_bits(a.rho, b.rho) && same_bits(a.u, b.u) && same_bits(a.v, b.v) &&
         same_bits(a.p, b.p);
}

struct Case {
  thinfsi::fluid::Grid grid;
  thinfsi::fluid::Boundaries bc;  // outflow everywhere
  thinfsi::fluid::SolverOptions options;
  Case() {
    grid.nx = 160, grid.ny = 120, grid.dx = grid.dy = 1.0 / 48;
    options.threads = 1;
  }
  std::unique_ptr<thinfsi::fluid::Solver> solver() const {
    auto s = std::make_unique<thinfsi::fluid::Solver>(grid, thinfsi::fluid::Gas{}, bc, options);
    s->set_initial([](double x, double y) {
      return Primitive{1 + 0.3 * std::sin(7 * x + 3 * y), 0.8 + 0.2 * std::cos(5 * y),
                       0.1 * std::sin(9 * x), 1 + 0.4 * std::cos(4 * x - 6 * y)};
    });
    return s;
  }
};

// Blocks P x Q of the grid, as the MPI ranks split it (even splits).
std::vector<CellBox> blocks(int nx, int ny, int p, int q) {
  std::vector<CellBox> out;
  for (int b = 0; b < q; ++b)
    for (int a = 0; a < p; ++a)
      out.push_back({nx * a / p, nx * (a + 1) / p, ny * b / q, ny * (b + 1) / q});
  return out;
}

// The (cell, side) pairs of a band whose ghost value an extrapolation could solve: every cell's
// for the side it is not on, a covered cell's for both.
std::size_t ghost_pairs(const thinfsi::ghost::Band& band) {
  std::size_t n = 0;
  for (const thinfsi::ghost::BandCell& c : band.cells())
    n += c.covered() ? 2 : 1;
  return n;
}

// Compares one block's ghost fluid with the whole grid's on the same flow; whether the block's
// window kept fewer cells than the whole band. `cut` counts the blocks whose sweeps solved fewer
// ghost values than their window holds (the closure: GhostFluid::keep_closure).
bool check_block(const Case& s, const Rod& rod, const Rod& moved, const CellBox& block, int& cut) {
  const thinfsi::fluid::Grid& g = s.grid;
  const auto whole_solver = s.solver(), part_solver = s.solver();
  thinfsi::fluid::Solver &whole = *whole_solver, &part = *part_solver;
  part.set_block(block.j0, block.j1, block.i0, block.i1, nullptr);
  GhostFluid gw(whole, rod), gp(part, rod);
  const std::string where = "block [" + std::to_string(block.i0) + ", " + std::to_string(block.i1) +
                            ") x [" + std::to_string(block.j0) + ", " + std::to_string(block.j1) +
                            ")";
  // The flow everywhere (as the exchanges make it in the window).
  const thinfsi::fluid::Extent& e = whole.state().ext;
  Field4 W(e);
  for (int j = -e.ng; j < e.ny + e.ng; ++j)
    for (int i = -e.ng; i < e.nx + e.ng; ++i)
      W.set_prim(i, j, whole.primitive(i, j));
  gw.before_fluxes(g, W), gp.before_fluxes(g, W);
  EXPECT_EQ(gw.extrapolated_cells(), ghost_pairs(gw.band())) << "the whole grid solves every ghost";
  cut += gp.extrapolated_cells() < ghost_pairs(gp.band());
  // Ghost values within radius + 3 cells of the block (what its residuals and samples read).
  const int reach = int(std::ceil(gw.band().radius() / g.dx)) + 3;
  const CellBox near{block.i0 - reach, block.i1 + reach, block.j0 - reach, block.j1 + reach};
  int compared = 0;
  for (std::size_t b = 0; b < gw.band().size(); ++b) {
    const thinfsi::ghost::BandCell& c = gw.band().cells()[b];
    if (!near.contains(c.i, c.j)) continue;
    const int m = gp.band().find(c.i, c.j);
    EXPECT_GE(m, 0) << where << ": cell " << c.i << ' ' << c.j << " missing from the window";
    if (m < 0) return false;
    for (int side : {1, -1})
      EXPECT_TRUE(same_bits(gw.ghost(b, side), gp.ghost(std::size_t(m), side)))
          << where << ": ghost of cell " << c.i << ' ' << c.j << " side " << side;
    ++compared;
  }
  // The corrected residuals of the block's cells.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Field4 Rw(e), Rp(e);
  for (Field4* R : {&Rw, &Rp})
    for (auto& a : R->c)
      a.assign(a.size(), nan);
  gw.correct_residual(g, W, Rw), gp.correct_residual(g, W, Rp);
  for (int j = block.j0; j < block.j1; ++j)
    for (int i = block.i0; i < block.i1; ++i)
      for (int k = 0; k < 4; ++k)
        EXPECT_TRUE(same_bits(Rw[k][e.idx(i, j)], Rp[k][e.idx(i, j)]))
            << where << ": residual " << k << " of cell " << i << ' ' << j;
  // Face pressures at the rod's points that lie in the block (the centerline point's cell).
  gw.refresh(whole.state()), gp.refresh(part.state());
  for (std::size_t k = 0; k < rod.segments(); ++k)
    for (int q = 0; q < 16; ++q) {
      const thinfsi::ghost::Vec2 x = rod.point_at(k, (q + 0.5) / 16);
      const int i = int(std::clamp(std::floor((x.x - g.x0) / g.dx), 0.0, double(g.nx - 1)));
      const int j = int(std::clamp(std::floor((x.y - g.y0) / g.dy), 0.0, double(g.ny - 1)));
      if (!block.contains(i, j)) continue;
      const auto fw = gw.face_pressures(x, rod.normal(k)), fp = gp.face_pressures(x, rod.normal(k));
      EXPECT_TRUE(same_bits(fw.p_plus, fp.p_plus) && same_bits(fw.p_minus, fp.p_minus))
          << where << ": pressures at " << x.x << ' ' << x.y;
    }
  // A move repairs the block's cells alike.
  gw.move_rod(moved, whole.state()), gp.move_rod(moved, part.state());
  for (int j = block.j0; j < block.j1; ++j)
    for (int i = block.i0; i < block.i1; ++i)
      for (int k = 0; k < 4; ++k)
        EXPECT_TRUE(same_bits(whole.state()[k][e.idx(i, j)], part.state()[k][e.idx(i, j)]))
            << where << ": cell " << i << ' ' << j << " after the move";
  return gp.band().size() < gw.band().size();
}

// `oblique`: a rod at an angle to both axes, whose windows stay smaller than the whole band (the
// upwind chains of a rod along an axis run its whole length: a window then spans the rod).
void check_rod(const Rod& rod, const Rod& moved, bool oblique) {
  const Case s;
  int smaller = 0, cut = 0;
  for (const auto& [p, q] : {std::pair{2, 2}, std::pair{4, 1}, std::pair{1, 4}, std::pair{4, 3}})
    for (const CellBox& b : blocks(s.grid.nx, s.grid.ny, p, q)) {
      // blocks the band does not reach have nothing to compare
      const auto part = s.solver();
      part->set_block(b.j0, b.j1, b.i0, b.i1, nullptr);
      if (GhostFluid(*part, rod).band().size() == 0) continue;
      smaller += check_block(s, rod, moved, b, cut);
    }
  if (oblique) {
    EXPECT_GT(smaller, 4) << "the windows kept the whole band: the test shows nothing";
    EXPECT_GT(cut, 4) << "every block solved its whole window: the closure cut nothing";
  }
}

}  // namespace

TEST(BandWindow, WholeGridKeepsTheWholeBand) {
  const Case s;
  const thinfsi::fluid::Extent e = s.solver()->state().ext;
  const CellBox w = thinfsi::ghost::band_window(s.grid, e, 0.1, {0, s.grid.nx, 0, s.grid.ny});
  EXPECT_TRUE((w == CellBox{-e.ng, s.grid.nx + e.ng, -e.ng, s.grid.ny + e.ng}));
  // a block: widened by 3 radius / h + 5 cells, clipped to the padded grid
  const CellBox b = thinfsi::ghost::band_window(s.grid, e, 2.0 / 48, {10, 20, 0, 24});
  EXPECT_TRUE((b == CellBox{-1, 31, -e.ng, 35}))
      << b.i0 << ' ' << b.i1 << ' ' << b.j0 << ' ' << b.j1;
}

TEST(BandWindow, BentMovingRodAcrossBlocks) {
  Rod rod;
  rod.points = {{0.5, 1.9}, {1.6, 1.2}, {2.9, 0.6}};
  rod.velocity = {{0.0, 0.1}, {0.05, 0.0}, {0.0, -0.1}};
  rod.thickness = 0.7 / 48;
  check_rod(rod, thinfsi::ghost::translated(rod, {0.013, -0.021}), true);
}

TEST(BandWindow, ThickVerticalRodOnABlockBoundary) {
  Rod rod;  // on x = 80 cells, a boundary of 2x2, 4x1, 4x3; from the bottom across y = 60 cells
  rod.points = {{80.0 / 48, 0.0}, {80.0 / 48, 1.0}, {80.0 / 48, 1.9}};
  rod.thickness = 4.2 / 48;
  Rod moved = rod;
  moved.points[2].x += 0.03, moved.points[1].x += 0.01;
  check_rod(rod, moved, false);
}

// A vertical rod at rest (the paper's held phase): the upwind chains stay across the rod, so each
// block's window is its first one, the block widened by 3 radius / h + 5 cells (the cost model's
// assumption, fluid_service/parallel/process_grid.cpp), with the whole band's bits. At these ends
// (generic numbers) the closest point's y differs from the cell centre's by a rounding error in
// many cells; that noise does not chain the cells along the rod either.
TEST(BandWindow, VerticalRodAtRestKeepsItsFirstWindow) {
  const Case s;
  Rod rod;
  const double x = 70.3 / 48;
  rod.points = {{x, 0.13436424411240122}, {x, 0.9970546073559107}, {x, 2.3}};
  rod.thickness = 0.7 / 48;
  const Rod moved = thinfsi::ghost::translated(rod, {0.011, 0.0});
  int checked = 0;
  for (int q : {4, 8})
    for (const CellBox& b : blocks(s.grid.nx, s.grid.ny, 1, q)) {
      const auto part = s.solver();
      part->set_block(b.j0, b.j1, b.i0, b.i1, nullptr);
      const GhostFluid g(*part, rod);
      if (g.band().size() == 0) continue;
      const CellBox first =
          thinfsi::ghost::band_window(s.grid, part->state().ext, g.band().radius(), b);
      const CellBox& w = g.band().window();
      EXPECT_TRUE(w == first) << "block rows [" << b.j0 << ", " << b.j1 << "): window rows ["
                              << w.j0 << ", " << w.j1 << "), first [" << first.j0 << ", "
                              << first.j1 << ")";
      int cut = 0;
      EXPECT_TRUE(check_block(s, rod, moved, b, cut)) << "rows [" << b.j0 << ", " << b.j1 << ")";
      ++checked;
    }
  EXPECT_GE(checked, 8);
}

TEST(BandWindow, RodLeavingTheDomain) {
  Rod rod;  // from inside to beyond the left and bottom sides
  rod.points = {{1.2, 1.0}, {-0.1, -0.05}};
  rod.thickness = 2.0 / 48;
  check_rod(rod, thinfsi::ghost::translated(rod, {0.02, 0.01}), true);
}

// A rod a few degrees from the vertical, whose upwind chains run far along it, moved 40 times by
// less than a cell: each move starts from the window the last one ended with (and every
// GhostFluid::kFreshWindow moves from the block again), and the block's cells and its ghost
// values stay the whole band's bits at every move. The cells outside the block are copied from
// the whole grid's after each move, as the team's exchange brings them.
TEST(BandWindow, ManyMovesOfARodNearlyAlongAnAxis) {
  const Case s;
  const thinfsi::fluid::Grid& g = s.grid;
  Rod rod;
  rod.points = {{1.40, 0.20}, {1.455, 1.25}, {1.51, 2.30}};  // 3 degrees from the vertical
  rod.thickness = 0.7 / 48;
  static_assert(GhostFluid::kFreshWindow < 40);
  int warm = 0;  // moves that tried fewer windows than a fresh start
  for (const CellBox& b : blocks(g.nx, g.ny, 1, 4)) {
    const auto whole_solver = s.solver(), part_solver = s.solver();
    thinfsi::fluid::Solver &whole = *whole_solver, &part = *part_solver;
    part.set_block(b.j0, b.j1, b.i0, b.i1, nullptr);
    GhostFluid gw(whole, rod), gp(part, rod);
    const thinfsi::fluid::Extent& e = whole.state().ext;
    const int reach = int(std::ceil(gw.band().radius() / g.dx)) + 3;
    const CellBox near{b.i0 - reach, b.i1 + reach, b.j0 - reach, b.j1 + reach};
    for (int m = 1; m <= 40; ++m) {
      const std::string where = "rows [" + std::to_string(b.j0) + ", " + std::to_string(b.j1) +
                                "), move " + std::to_string(m);
      const Rod moved = thinfsi::ghost::translated(rod, {0.003 * m, 0.0005 * m});
      gw.move_rod(moved, whole.state()), gp.move_rod(moved, part.state());
      for (int j = -e.ng; j < e.ny + e.ng; ++j)
        for (int i = -e.ng; i < e.nx + e.ng; ++i) {
          const std::size_t n = e.idx(i, j);
          for (int k = 0; k < 4; ++k) {
            if (b.contains(i, j))
              ASSERT_TRUE(same_bits(whole.state()[k][n], part.state()[k][n]))
                  << where << ": cell " << i << ' ' << j;
            else
              part.state()[k][n] = whole.state()[k][n];
          }
        }
      gw.refresh(whole.state()), gp.refresh(part.state());
      for (std::size_t c = 0; c < gw.band().size(); ++c) {
        const thinfsi::ghost::BandCell& cell = gw.band().cells()[c];
        if (!near.contains(cell.i, cell.j)) continue;
        const int p = gp.band().find(cell.i, cell.j);
        ASSERT_GE(p, 0) << where << ": cell " << cell.i << ' ' << cell.j << " not in the window";
        for (int side : {1, -1})
          ASSERT_TRUE(same_bits(gw.ghost(c, side), gp.ghost(std::size_t(p), side)))
              << where << ": ghost of cell " << cell.i << ' ' << cell.j << " side " << side;
      }
      // The window holds a fresh one's; a warm move tried fewer windows than a fresh start.
      const GhostFluid fresh(part, moved);
      const CellBox &w = gp.band().window(), &f = fresh.band().window();
      EXPECT_TRUE(w.i0 <= f.i0 && w.i1 >= f.i1 && w.j0 <= f.j0 && w.j1 >= f.j1) << where;
      if (m % GhostFluid::kFreshWindow == 0) {
        EXPECT_EQ(gp.window_tries(), fresh.window_tries()) << where << ": a fresh start";
      }
      warm += gp.window_tries() < fresh.window_tries();
    }
  }
  EXPECT_GT(warm, 40) << "the moves tried as many windows as fresh starts: the test shows nothing";
}
