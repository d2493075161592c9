// Static nested refinement around the tips of a fixed rod (see tip_refinement.hpp).
#include "ghost/tip_refinement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fluid/stage_hooks.hpp"

namespace thinfsi::ghost {

using thinfsi::fluid::Conserved;
using thinfsi::fluid::Field4;
using thinfsi::fluid::Grid;
using thinfsi::fluid::Primitive;
using thinfsi::fluid::Solver;

namespace {

// The side of the rod a point is on (eq. 25 with the closest point over all segments) and its
// distance to the centerline.
int rod_side(const Rod& rod, Vec2 p, double& dist) {
  dist = std::numeric_limits<double>::infinity();
  int side = 1;
  for (std::size_t k = 0; k < rod.segments(); ++k) {
    const Vec2 a = rod.points[k], b = rod.points[k + 1];
    const Vec2 cp = rod.point_at(k, closest_parameter(p, a, b));
    const double d = norm(p - cp);
    if (d < dist) dist = d, side = dot(p - cp, rod.normal(k)) >= 0 ? 1 : -1;
  }
  return side;
}

// The side to read cell (i, j) of `band`'s grid from, for a value at point x on side `side`: that
// side (its ghost value where the cell is not on it) when the segment from x to the cell's centre
// meets the thickened rod, else the cell's own side (its real value). Ahead of a tip the cells of
// the band are on either side of the centerline's extension without any rod between them; their
// ghost values there are never read by the scheme and are not to be read here either.
int read_side(const Band& band, int i, int j, Vec2 x, int side) {
  const Grid& g = band.grid();
  const Vec2 c{g.xc(i), g.yc(j)};
  if (band.crosses(x, c)) return side;
  const int b = band.find(i, j);
  return b < 0 ? side : band.cells()[std::size_t(b)].sign;
}

// The flux the solver computes on the face below cell (i, j) in direction dir (0: the x face
// i - 1/2, 1: the y face j - 1/2) from the primitive field W.
Conserved face_flux_at(const Solver& solver, const Field4& W, int i, int j, int dir) {
  if (dir == 0)
    return solver.stencil_flux(W.prim(i - 2, j), W.prim(i - 1, j), W.prim(i, j), W.prim(i + 1, j));
  using thinfsi::fluid::swap_uv;
  return swap_uv(solver.stencil_flux(swap_uv(W.prim(i, j - 2)), swap_uv(W.prim(i, j - 1)),
                                     swap_uv(W.prim(i, j)), swap_uv(W.prim(i, j + 1))));
}

// Whether a face's 4-cell stencil holds a covered cell or cells on both sides of the rod: then
// the ghost fluid computes the face's flux from ghost values, and it is not refluxed. (Cells
// outside the band are on the side of their neighbours in it.)
bool stencil_crosses(const Band& band, int i, int j, int dir) {
  int side = 0;
  for (int q = -2; q <= 1; ++q) {
    const int b = band.find(dir == 0 ? i + q : i, dir == 0 ? j : j + q);
    if (b < 0) continue;
    const BandCell& c = band.cells()[std::size_t(b)];
    if (c.covered() || (side != 0 && c.sign != side)) return true;
    side = c.sign;
  }
  return false;
}

Conserved operator_mean(const Conserved& a, const Conserved& b) {
  return {0.5 * (a.rho + b.rho), 0.5 * (a.mu + b.mu), 0.5 * (a.mv + b.mv), 0.5 * (a.E + b.E)};
}

// Fills a patch's margin and halo from its parent every stage (bilinear, side by side).
class Fill final : public thinfsi::fluid::RowExchange {
 public:
  struct Cell {
    std::size_t n = 0;   // index in the patch's field
    int i0 = 0, j0 = 0;  // parent cell at the lower left of the bilinear stencil
    double ax = 0, ay = 0;
    int side[4] = {1, 1, 1, 1};  // the side each corner is read from (i0, j0), (i0 + 1, j0), ...
  };
  std::vector<Cell> cells;
  const GhostFluid* parent = nullptr;
  thinfsi::fluid::Gas gas;

  void conserved(Field4& U) override {
    for (const Cell& c : cells) {
      const Primitive a = parent->side_value(c.i0, c.j0, c.side[0]);
      const Primitive b = parent->side_value(c.i0 + 1, c.j0, c.side[1]);
      const Primitive d = parent->side_value(c.i0, c.j0 + 1, c.side[2]);
      const Primitive e = parent->side_value(c.i0 + 1, c.j0 + 1, c.side[3]);
      const double wa = (1 - c.ax) * (1 - c.ay), wb = c.ax * (1 - c.ay), wd = (1 - c.ax) * c.ay,
                   we = c.ax * c.ay;
      const Primitive w{wa * a.rho + wb * b.rho + wd * d.rho + we * e.rho,
                        wa * a.u + wb * b.u + wd * d.u + we * e.u,
                        wa * a.v + wb * b.v + wd * d.v + we * e.v,
                        wa * a.p + wb * b.p + wd * d.p + we * e.p};
      const Conserved q = thinfsi::fluid::to_conserved(w, gas);
      U.c[0][c.n] = q.rho, U.c[1][c.n] = q.mu, U.c[2][c.n] = q.mv, U.c[3][c.n] = q.E;
    }
  }
  void primitives(Field4&) override {}
  bool all_ok(bool ok) override { return ok; }
};

// A patch's face fluxes on its parent's faces: the mean of the two fine faces, each stage (the
// last stage's stay: at a steady state every stage's are the same).
class Recorder final : public thinfsi::fluid::StageHook {
 public:
  const Solver* solver = nullptr;
  std::vector<std::array<int, 5>> faces;  // i1, j1, i2, j2, dir of the two fine faces
  std::vector<Conserved> mean;
  bool ready = false;  // mean holds fluxes (after the patch's first stage)

  void before_fluxes(const Grid&, const Field4&) override {}
  void correct_residual(const Grid&, const Field4& W, Field4&) override {
    ready = true;
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const auto& f = faces[k];
      mean[k] = operator_mean(face_flux_at(*solver, W, f[0], f[1], f[4]),
                              face_flux_at(*solver, W, f[2], f[3], f[4]));
    }
  }
};

}  // namespace

// A parent level's refluxing: the residual of each parent cell next to a patch takes the
// patch's flux on their shared face in place of its own.
struct TipRefinement::Reflux final : public thinfsi::fluid::StageHook {
  struct Face {
    int i = 0, j = 0, dir = 0;  // the face below cell (i, j) along dir
    int ci = 0, cj = 0;         // the parent cell outside the patch that the face bounds
    double sign = 1;            // +1: the face is that cell's upper face, -1: its lower face
    const Recorder* child = nullptr;
    std::size_t k = 0;  // the face's entry in child->mean
  };
  const Solver* solver = nullptr;
  std::vector<Face> faces;

  void before_fluxes(const Grid&, const Field4&) override {}
  void correct_residual(const Grid& grid, const Field4& W, Field4& R) override {
    for (const Face& f : faces) {
      if (!f.child->ready) continue;  // the base's first step: the patch has no fluxes yet
      const Conserved fp = face_flux_at(*solver, W, f.i, f.j, f.dir);
      const Conserved& fc = f.child->mean[f.k];
      const double s = f.sign / (f.dir == 0 ? grid.dx : grid.dy);
      const std::size_t n = R.ext.idx(f.ci, f.cj);
      R.c[0][n] += s * (fp.rho - fc.rho), R.c[1][n] += s * (fp.mu - fc.mu);
      R.c[2][n] += s * (fp.mv - fc.mv), R.c[3][n] += s * (fp.E - fc.E);
    }
  }
};

struct TipRefinement::Patch {
  int level = 0;
  Solver* parent = nullptr;
  GhostFluid* parent_ghost = nullptr;
  int I0 = 0, I1 = 0, J0 = 0, J1 = 0;  // the parent's cells the patch covers
  int m = 0;                           // margin
  std::unique_ptr<Solver> solver;
  std::unique_ptr<GhostFluid> ghost;
  Fill fill;
  Recorder recorder;
  Reflux reflux;  // as the parent of the next level's patch
  thinfsi::fluid::StageHooks hooks;
  // restriction: parent cell (i, j) <- mean of the four children from (ci, cj), side `side`
  struct Coarse {
    int i = 0, j = 0, ci = 0, cj = 0;
    int side[4] = {1, 1, 1, 1};  // the side each child is read from (read_side)
  };
  std::vector<Coarse> coarse;
  double xa = 0, xb = 0, ya = 0, yb = 0;  // where the patch's samples are its own (load_points)
  double spacing() const { return std::max(solver->grid().dx, solver->grid().dy); }
};

int auto_levels(const TipRefinementOptions& o, double h) {
  int k = 0;
  double d = o.size, hk = h;
  while (k < 30) {
    hk *= 0.5;
    if (d / hk < o.min_cells) break;
    ++k, d /= o.shrink;
  }
  return k;
}

TipRefinement::TipRefinement(Solver& base, GhostFluid& base_ghost, const Rod& rod,
                             const GhostOptions& ghost, const TipRefinementOptions& options,
                             const std::function<Primitive(double, double)>& initial)
    : base_(base), base_ghost_(base_ghost), rod_(rod) {
  if (options.margin < 2 || options.margin % 2 != 0)
    throw std::invalid_argument("tip refinement: margin " + std::to_string(options.margin) +
                                " must be even and at least 2 (cells of the patch)");
  if (!(options.size > 0) || !(options.shrink >= 2))
    throw std::invalid_argument("tip refinement: size must be positive and shrink at least 2");
  const Grid& g0 = base.grid();
  levels_ = options.levels >= 0 ? options.levels : auto_levels(options, std::max(g0.dx, g0.dy));
  base_reflux_ = std::make_unique<Reflux>();
  base_reflux_->solver = &base;
  base_hooks_ = std::make_unique<thinfsi::fluid::StageHooks>(
      std::vector<thinfsi::fluid::StageHook*>{&base_ghost, base_reflux_.get()});
  base.set_stage_hook(base_hooks_.get());
  const std::vector<Vec2> centres = options.centres.empty()
                                        ? std::vector<Vec2>{rod.points.front(), rod.points.back()}
                                        : options.centres;
  const std::size_t ntips = centres.size();
  const int m = options.margin, ng = thinfsi::fluid::kHalo;
  const int need = (m + ng) / 2 + 2;  // parent cells beyond the box the patch reads, and 1 more
  double half = options.size;
  for (int level = 1; level <= levels_; ++level, half /= options.shrink) {
    for (std::size_t tip = 0; tip < ntips; ++tip) {
      auto p = std::make_unique<Patch>();
      p->level = level, p->m = m;
      Patch* up = level == 1 ? nullptr : patches_[patches_.size() - ntips].get();
      p->parent = up ? up->solver.get() : &base;
      p->parent_ghost = up ? up->ghost.get() : &base_ghost;
      const Grid& pg = p->parent->grid();
      p->I0 = int(std::floor((centres[tip].x - half - pg.x0) / pg.dx));
      p->I1 = int(std::ceil((centres[tip].x + half - pg.x0) / pg.dx));
      p->J0 = int(std::floor((centres[tip].y - half - pg.y0) / pg.dy));
      p->J1 = int(std::ceil((centres[tip].y + half - pg.y0) / pg.dy));
      // the parent's own cells: the base's interior, or the parent patch's inside its margin
      const int lo = up ? up->m + 2 : 2;
      const int hix = pg.nx - lo, hiy = pg.ny - lo;
      const std::string where = "tip refinement: level " + std::to_string(level) + " around (" +
                                std::to_string(centres[tip].x) + ", " +
                                std::to_string(centres[tip].y) + ")";
      if (p->I0 - need < lo || p->I1 + need > hix || p->J0 - need < lo || p->J1 + need > hiy)
        throw std::invalid_argument(
            where + " (half-width " + std::to_string(half) +
            ") does not fit inside its parent with the cells it reads; use a smaller size, "
            "fewer levels or a larger domain");
      for (std::size_t t = 0; t < tip; ++t) {  // a level's patches, with what they read, apart
        const Patch& o = *patches_[patches_.size() - tip + t];
        const Grid& og = o.parent->grid();
        const double ex = need * pg.dx, ey = need * pg.dy;
        if (pg.x0 + p->I0 * pg.dx - ex < og.x0 + o.I1 * og.dx + ex &&
            og.x0 + o.I0 * og.dx - ex < pg.x0 + p->I1 * pg.dx + ex &&
            pg.y0 + p->J0 * pg.dy - ey < og.y0 + o.J1 * og.dy + ey &&
            og.y0 + o.J0 * og.dy - ey < pg.y0 + p->J1 * pg.dy + ey)
          throw std::invalid_argument(where + " overlaps the one around (" +
                                      std::to_string(centres[t].x) + ", " +
                                      std::to_string(centres[t].y) + "); use a smaller size");
      }
      Grid g;
      g.dx = 0.5 * pg.dx, g.dy = 0.5 * pg.dy;
      g.nx = 2 * (p->I1 - p->I0) + 2 * m, g.ny = 2 * (p->J1 - p->J0) + 2 * m;
      g.x0 = pg.x0 + p->I0 * pg.dx - m * g.dx, g.y0 = pg.y0 + p->J0 * pg.dy - m * g.dy;
      thinfsi::fluid::Boundaries bc;  // all outflow: the fill overwrites the halo anyway
      p->solver = std::make_unique<Solver>(g, base.gas(), bc, base.options());
      p->solver->set_initial(initial);
      Rod r = rod;
      r.thickness = options.thickness_cells * std::max(g.dx, g.dy);
      p->ghost = std::make_unique<GhostFluid>(*p->solver, r, ghost);
      build_fill(*p);
      build_restriction(*p);
      build_reflux(*p, up ? up->reflux : *base_reflux_);
      p->recorder.mean.assign(p->recorder.faces.size(), Conserved{});
      p->reflux.solver = p->solver.get();
      p->hooks = thinfsi::fluid::StageHooks({p->ghost.get(), &p->recorder, &p->reflux});
      p->solver->set_stage_hook(&p->hooks);
      p->xa = g.x0 + (m + 3) * g.dx, p->xb = g.x0 + (g.nx - m - 3) * g.dx;
      p->ya = g.y0 + (m + 3) * g.dy, p->yb = g.y0 + (g.ny - m - 3) * g.dy;
      patches_.push_back(std::move(p));
    }
  }
}

// The cells of the patch's margin ring and halo, each with its parent's bilinear stencil and
// the side each corner is read from.
void TipRefinement::build_fill(Patch& p) {
  const Grid& g = p.solver->grid();
  const Grid& pg = p.parent->grid();
  const Rod& r = p.ghost->rod();
  const int m = p.m, ng = thinfsi::fluid::kHalo;
  // the fill: the margin ring and the halo
  p.fill.parent = p.parent_ghost, p.fill.gas = base_.gas();
  const thinfsi::fluid::Extent& ext = p.solver->state().ext;
  const Band& pb = p.parent_ghost->band();
  for (int j = -ng; j < g.ny + ng; ++j)
    for (int i = -ng; i < g.nx + ng; ++i) {
      if (i >= m && i < g.nx - m && j >= m && j < g.ny - m) continue;
      double dist = 0;
      const Vec2 x{g.xc(i), g.yc(j)};
      const int side = rod_side(rod_, x, dist);
      if (dist < 0.5 * r.thickness) continue;  // covered: the patch's ghost fluid sets it
      Fill::Cell c;
      const double fx = (x.x - pg.x0) / pg.dx - 0.5, fy = (x.y - pg.y0) / pg.dy - 0.5;
      c.i0 = int(std::floor(fx)), c.j0 = int(std::floor(fy));
      c.ax = fx - c.i0, c.ay = fy - c.j0, c.n = ext.idx(i, j);
      for (int q = 0; q < 4; ++q)
        c.side[q] = read_side(pb, c.i0 + q % 2, c.j0 + q / 2, x, side);
      p.fill.cells.push_back(c);
    }
  p.solver->set_rows(0, g.ny, &p.fill);
}

// The parent's cells under the patch, each with its four children and the side each is read from.
void TipRefinement::build_restriction(Patch& p) {
  const Grid& pg = p.parent->grid();
  const int m = p.m;
  const double hs_parent = 0.5 * p.parent_ghost->rod().thickness;
  for (int J = p.J0; J < p.J1; ++J)
    for (int I = p.I0; I < p.I1; ++I) {
      double dist = 0;
      const Vec2 x{pg.xc(I), pg.yc(J)};
      const int side = rod_side(rod_, x, dist);
      if (dist < hs_parent) continue;  // covered on the parent: its ghost fluid sets it
      Patch::Coarse c{I, J, m + 2 * (I - p.I0), m + 2 * (J - p.J0)};
      for (int q = 0; q < 4; ++q)
        c.side[q] = read_side(p.ghost->band(), c.ci + q % 2, c.cj + q / 2, x, side);
      p.coarse.push_back(c);
    }
}

// The parent's faces on the patch's boundary whose stencils stay on one side of the rod, each
// with the two fine faces that make up its flux.
void TipRefinement::build_reflux(Patch& p, Reflux& parent) {
  const Grid& g = p.solver->grid();
  const int m = p.m;
  p.recorder.solver = p.solver.get();
  const Band& pb = p.parent_ghost->band();
  const Band& fb = p.ghost->band();
  auto add_face = [&](int i, int j, int dir, int ci, int cj, double sign, std::array<int, 5> fine) {
    if (stencil_crosses(pb, i, j, dir) || stencil_crosses(fb, fine[0], fine[1], dir) ||
        stencil_crosses(fb, fine[2], fine[3], dir))
      return;
    Reflux::Face f;
    f.i = i, f.j = j, f.dir = dir, f.ci = ci, f.cj = cj, f.sign = sign;
    f.child = &p.recorder, f.k = p.recorder.faces.size();
    p.recorder.faces.push_back(fine);
    parent.faces.push_back(f);
  };
  for (int J = p.J0; J < p.J1; ++J) {
    const int jf = m + 2 * (J - p.J0);
    add_face(p.I0, J, 0, p.I0 - 1, J, 1, {m, jf, m, jf + 1, 0});
    add_face(p.I1, J, 0, p.I1, J, -1, {g.nx - m, jf, g.nx - m, jf + 1, 0});
  }
  for (int I = p.I0; I < p.I1; ++I) {
    const int ifn = m + 2 * (I - p.I0);
    add_face(I, p.J0, 1, I, p.J0 - 1, 1, {ifn, m, ifn + 1, m, 1});
    add_face(I, p.J1, 1, I, p.J1, -1, {ifn, g.ny - m, ifn + 1, g.ny - m, 1});
  }
}

TipRefinement::~TipRefinement() {
  base_.set_stage_hook(&base_ghost_);
}

void TipRefinement::step(double dt) {
  base_.step(dt);
  base_ghost_.refresh(base_.state());
  for (auto& p : patches_) {
    p->solver->step(p->solver->stable_dt());
    p->ghost->refresh(p->solver->state());
  }
  restrict_to_parents();
}

void TipRefinement::restrict_to_parents() {
  const thinfsi::fluid::Gas& gas = base_.gas();
  for (auto it = patches_.rbegin(); it != patches_.rend(); ++it) {
    Patch& p = **it;
    Field4& Up = p.parent->state();
    for (const Patch::Coarse& c : p.coarse) {
      Conserved sum{};
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const int i = c.ci + a, j = c.cj + b;
          // a child outside the band is real on every side: its own conserved values
          const Conserved q =
              p.ghost->band().find(i, j) < 0
                  ? p.solver->state().cons(i, j)
                  : thinfsi::fluid::to_conserved(p.ghost->side_value(i, j, c.side[2 * b + a]), gas);
          sum.rho += q.rho, sum.mu += q.mu, sum.mv += q.mv, sum.E += q.E;
        }
      const std::size_t n = Up.ext.idx(c.i, c.j);
      Up.c[0][n] = 0.25 * sum.rho, Up.c[1][n] = 0.25 * sum.mu;
      Up.c[2][n] = 0.25 * sum.mv, Up.c[3][n] = 0.25 * sum.E;
    }
    // the parent's ghost values from its restricted state, before a finer level or the next
    // step's fill reads them
    if (it + 1 == patches_.rend() || (*(it + 1))->level != p.level) {
      // (after the last patch of this level: every patch of the level has restricted)
      if (p.level == 1)
        base_ghost_.refresh(base_.state());
      else
        for (auto& q : patches_)
          if (q->level == p.level - 1) q->ghost->refresh(q->solver->state());
    }
  }
}

void TipRefinement::prolong() {
  for (auto& p : patches_)
    p->fill.conserved(p->solver->state());
}

const Solver& TipRefinement::patch(std::size_t k) const {
  return *patches_.at(k)->solver;
}

Solver& TipRefinement::patch(std::size_t k) {
  return *patches_.at(k)->solver;
}

void TipRefinement::refresh() {
  base_ghost_.refresh(base_.state());
  for (auto& p : patches_)
    p->ghost->refresh(p->solver->state());
}

std::vector<TipRefinement::LoadPoint> TipRefinement::load_points(int per_cell) const {
  std::vector<LoadPoint> out;
  const Grid& g0 = base_.grid();
  const double h0 = std::max(g0.dx, g0.dy);
  for (std::size_t k = 0; k < rod_.segments(); ++k) {
    const Vec2 a = rod_.points[k], b = rod_.points[k + 1], d = b - a;
    const double len = norm(d);
    // the parameters where the segment enters or leaves a patch's own region (Liang-Barsky)
    std::vector<double> cuts{0.0, 1.0};
    for (const auto& p : patches_) {
      double t0 = 0, t1 = 1;
      auto clip = [&](double q, double r) {  // q t <= r
        if (q == 0) return r >= 0;
        const double t = r / q;
        if (q < 0)
          t0 = std::max(t0, t);
        else
          t1 = std::min(t1, t);
        return true;
      };
      if (clip(-d.x, a.x - p->xa) && clip(d.x, p->xb - a.x) && clip(-d.y, a.y - p->ya) &&
          clip(d.y, p->yb - a.y) && t0 < t1)
        cuts.push_back(t0), cuts.push_back(t1);
    }
    std::sort(cuts.begin(), cuts.end());
    const Vec2 n = rod_.normal(k);
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double u = cuts[c], v = cuts[c + 1];
      if (!(v > u)) continue;
      const Vec2 mid = rod_.point_at(k, 0.5 * (u + v));
      const GhostFluid* owner = &base_ghost_;
      double h = h0;
      int level = 0;
      for (const auto& p : patches_)
        if (p->level > level && mid.x > p->xa && mid.x < p->xb && mid.y > p->ya && mid.y < p->yb)
          owner = p->ghost.get(), h = p->spacing(), level = p->level;
      const int mq = std::max(1, int(std::ceil(per_cell * len * (v - u) / h)));
      for (int q = 0; q < mq; ++q) {
        const double s = u + (q + 0.5) * (v - u) / mq;
        out.push_back({rod_.point_at(k, s), n, len * (v - u) / mq, s, owner, level});
      }
    }
  }
  return out;
}

std::size_t TipRefinement::patches() const {
  return patches_.size();
}

std::size_t TipRefinement::refined_cells() const {
  std::size_t n = 0;
  for (const auto& p : patches_)
    n += std::size_t(p->solver->grid().nx) * std::size_t(p->solver->grid().ny);
  return n;
}

double TipRefinement::finest_spacing() const {
  double h = std::max(base_.grid().dx, base_.grid().dy);
  for (const auto& p : patches_)
    h = std::min(h, p->spacing());
  return h;
}

double TipRefinement::band_seconds() const {
  double s = 0;
  for (const auto& p : patches_) {
    const GhostTimers& t = p->ghost->timers();
    s += t.build + t.extrapolate + t.fluxes;
  }
  return s;
}

}  // namespace thinfsi::ghost
