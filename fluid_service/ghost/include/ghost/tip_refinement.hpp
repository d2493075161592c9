// Static nested refinement around the tips of a fixed rod, for steady runs (docs/validation.md,
// "Refinement at the tips"; docs/method.md section 3, "Refinement at the tips").
//
// Around each tip, level k = 1..K is a uniform patch of spacing h / 2^k over the square of
// half-width D_k = size / shrink^(k-1) centred on the tip (aligned with its parent's cells and
// nested in it). With shrink = 4 the spacing near the tip goes like h sqrt(d / size) at distance d:
// the conical flow's second-order error density, ~ (h_k / d)^2, then integrates to O(h^2 log h)
// along a face where the same error on one uniform grid integrates to O(h) (the argument is in
// docs/validation.md). Each patch is a thinfsi::fluid::Solver with its own GhostFluid (the rod's
// thickness scaled to the patch's cells), and the levels are coupled by
//   - prolongation: every stage, a margin of `margin` cells around each patch (and its halo) takes
//     the bilinear interpolation of its parent's values as seen from the cell's side of the rod
//     (GhostFluid::side_value: real or ghost);
//   - restriction: after every step, each parent cell under a patch takes the mean of its four
//     children's values for its side of the rod;
//   - refluxing: the residual of a parent cell next to a patch uses the patch's face fluxes (the
//     mean of the two fine faces) on the shared face, so that the composite steady state is
//     conservative there; faces whose stencils reach the rod's band are left as they are (the
//     ghost fluid method is not conservative at the rod anyway).
// Time stepping is local: one step of every patch per step of the base, each with its own CFL
// time step. Only the steady state means anything (a transient is not time-accurate), and the
// rod must not move.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"

namespace thinfsi::ghost {

struct TipRefinementOptions {
  // Refined levels above the base grid; 0: none; < 0: as many as keep at least `min_cells`
  // of a level's own cells in its half-width (auto_levels()).
  int levels = 0;
  double size = 0.2;             // half-width D_1 of level 1's square around a tip (length units)
  double shrink = 4.0;           // D_{k+1} = D_k / shrink (the spacing halves from level to level)
  int margin = 4;                // cells of each patch filled from its parent every stage (even)
  double min_cells = 16;         // for levels < 0
  double thickness_cells = 0.5;  // the rod's thickness on each level, in that level's cells
  // The centres of the nested squares; empty: the rod's two tips (its first and last nodes).
  // Other centres serve experiments (docs/validation.md: a patch the shock crosses, away from
  // the rod).
  std::vector<Vec2> centres;
};

// The number of levels that levels < 0 stands for on a base grid of spacing h.
int auto_levels(const TipRefinementOptions& o, double h);

class TipRefinement {
 public:
  // `base` and `base_ghost` are the base grid's solver and its ghost fluid (the base's stage
  // hook is replaced by one that runs `base_ghost` and then the refluxing). `initial` gives each
  // patch's first state, as the base's. Throws std::invalid_argument naming the level and tip
  // when a patch would not fit inside its parent or the domain, or when two patches overlap.
  TipRefinement(thinfsi::fluid::Solver& base, GhostFluid& base_ghost, const Rod& rod,
                const GhostOptions& ghost, const TipRefinementOptions& options,
                const std::function<thinfsi::fluid::Primitive(double x, double y)>& initial);
  ~TipRefinement();
  TipRefinement(const TipRefinement&) = delete;
  TipRefinement& operator=(const TipRefinement&) = delete;

  // One step of every level: the base with dt (at most its stable_dt), then each patch, level
  // by level, with its own stable time step; then the restriction, finest first.
  void step(double dt);
  void refresh();  // every level's ghost values from its current state (before load_points)
  // The two transfers step() makes, exposed for tests: each patch's margin and halo from its
  // parent (every stage does this), and each parent's cells under a patch from the patch's
  // (after every step, finest first; each parent's ghost values are refreshed after it).
  void prolong();
  void restrict_to_parents();

  // Quadrature of a load along the rod on the composite grid: each piece of the rod is sampled
  // on the finest level that holds it (two points per cell of that level), weight = length.
  struct LoadPoint {
    Vec2 x, n;
    double weight = 0;
    double s = 0;  // along the segment, in [0, 1]
    const GhostFluid* ghost = nullptr;
    int level = 0;
  };
  std::vector<LoadPoint> load_points(int per_cell = 2) const;

  int levels() const { return levels_; }
  std::size_t patches() const;
  const thinfsi::fluid::Solver& patch(std::size_t k) const;  // level by level, centre by centre
  thinfsi::fluid::Solver& patch(std::size_t k);
  std::size_t refined_cells() const;  // interior cells of all patches, margins included
  double finest_spacing() const;
  double band_seconds() const;  // the patches' ghost fluid timers, summed

 private:
  struct Patch;
  struct Reflux;
  void build_fill(Patch& p);                    // the margin and halo cells and their stencils
  void build_restriction(Patch& p);             // the parent's cells under the patch
  void build_reflux(Patch& p, Reflux& parent);  // the faces the two share
  thinfsi::fluid::Solver& base_;
  GhostFluid& base_ghost_;
  Rod rod_;
  int levels_ = 0;
  std::vector<std::unique_ptr<Patch>> patches_;  // level by level, tip by tip within a level
  std::unique_ptr<Reflux> base_reflux_;
  std::unique_ptr<thinfsi::fluid::StageHook> base_hooks_;
};

}  // namespace thinfsi::ghost
