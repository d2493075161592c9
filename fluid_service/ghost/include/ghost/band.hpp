// Narrow band around a thin rod: unsigned distance to the centerline, level set
// phi = distance - h_s / 2, closest point, and the pseudo-sign of eq. (25) (docs/method.md 3).
//
// Construction rasterises each segment's thickened neighbourhood column by column (or row by row
// for steep segments), so the cells visited are O(band cells + segments): never cells x segments.
// A cell covered by two segments keeps the closer one (the first on a tie).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fluid/grid.hpp"
#include "ghost/interface.hpp"

namespace thinfsi::ghost {

// The cells [i0, i1) x [j0, j1) (indices of the padded grid: -ng .. n + ng).
struct CellBox {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  bool contains(int i, int j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
  bool meets(const CellBox& o) const { return i0 < o.i1 && o.i0 < i1 && j0 < o.j1 && o.j0 < j1; }
  bool operator==(const CellBox& o) const {
    return i0 == o.i0 && i1 == o.i1 && j0 == o.j0 && j1 == o.j1;
  }
};

// Where a process that keeps the block `block` of the grid starts its band (the whole grid: the
// whole padded grid, as on one process): the block widened on each side by the cells its own
// cells' ghost values and pressure samples read (radius + 3 cells) and by the band's full width
// (2 radius + 2 cells). GhostFluid widens it further where the upwind sweep of eq. (22) reaches
// farther (docs/method.md section 3, "A band per block").
CellBox band_window(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext,
                    double radius, const CellBox& block);

struct BandCell {
  int i = 0, j = 0;
  double dist = 0;  // distance from the cell centre to the centerline
  double phi = 0;   // dist - h_s / 2: < 0 inside the rod's thickness ("covered")
  int sign = 1;     // eq. (25): +1 if d . n >= 0 (d from the closest point to the cell), else -1
  int seg = 0;      // segment of the closest point
  double s = 0;     // parameter of the closest point on that segment, in [0, 1]
  Vec2 cp;          // closest point
  Vec2 dir;         // unit vector from cp to the cell centre (the level set normal, eq. 24);
                    // the segment normal when the centre lies on the centerline
  bool covered() const { return phi < 0; }
};

class Band {
 public:
  // Cells (interior and halo) whose centre lies within h_s / 2 + width_cells * max(dx, dy) of the
  // centerline. Reuses its storage; resetting costs the previous band's size, not the grid's.
  void build(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext, const Rod& rod,
             double width_cells);
  // The band's cells within `window` only, in the order the whole band has them (the cells are
  // visited in the same sequence, those outside the window skipped); each cell as in the whole
  // band.
  void build(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Extent& ext, const Rod& rod,
             double width_cells, const CellBox& window);

  const std::vector<BandCell>& cells() const { return cells_; }
  std::size_t size() const { return cells_.size(); }
  int find(int i, int j) const {  // band index of cell (i, j), -1 outside the band
    return map_.contains(i, j) && !index_.empty() ? index_[slot_of(i, j)] : -1;
  }
  const Rod& rod() const { return rod_; }
  const thinfsi::fluid::Grid& grid() const { return grid_; }
  const thinfsi::fluid::Extent& extent() const { return ext_; }
  double radius() const { return radius_; }
  const CellBox& window() const { return window_; }  // the cells it was built over
  std::size_t visited() const { return visited_; }   // cells examined by the last build
  // Which build this band's cells come from: a number no other build of any band has had, so
  // that what was derived from a band (MpiTeam's exchange plan) can tell it is still the same.
  std::uint64_t generation() const { return generation_; }

  // Does the segment a-b meet the thickened rod (distance to some centerline segment <= h_s/2)?
  // This version tests every segment; crosses_near() tests those near two closest segments.
  bool crosses(Vec2 a, Vec2 b) const;
  bool crosses_near(Vec2 a, Vec2 b, int seg_a, int seg_b) const;
  // Same side (docs/method.md 3): the segment between the two cell centres does not cross the
  // thickened rod. Cells outside the band are on the same side as every cell within two cells
  // of them (the band is wider than the stencil). See docs/ghost.md on the sign condition.
  bool same_side(int i0, int j0, int i1, int j1) const;

 private:
  void visit(int i, int j, std::size_t seg);
  std::size_t slot_of(int i, int j) const {  // of a cell of map_ in index_
    return std::size_t(j - map_.j0) * std::size_t(map_.i1 - map_.i0) + std::size_t(i - map_.i0);
  }
  thinfsi::fluid::Grid grid_;
  thinfsi::fluid::Extent ext_;
  Rod rod_;
  double radius_ = 0;
  CellBox window_;
  CellBox map_;  // the cells of the window near the rod, which index_ covers
  std::vector<BandCell> cells_;
  std::vector<int> index_;     // dense map (i, j) of map_ -> band index, -1 elsewhere
  std::vector<Vec2> normals_;  // the rod's segment normals (Rod::normal), for build()
  std::size_t visited_ = 0;
  std::uint64_t generation_ = 0;
};

// Distance between the segments a0-a1 and b0-b1 (0 when they intersect).
double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);
// Closest point parameter s in [0, 1] of p on the segment a-b.
double closest_parameter(Vec2 p, Vec2 a, Vec2 b);

}  // namespace thinfsi::ghost