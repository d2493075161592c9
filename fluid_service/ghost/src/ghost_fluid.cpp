// The two-sided ghost fluid method (docs/method.md 3). See ghost_fluid.hpp and docs/ghost.md.
#include "ghost/ghost_fluid.hpp"

#include "fluid/muscl.hpp"
#include "ghost/key_sort.hpp"
#include "ordered_sweep.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace thinfsi::ghost {
namespace {

using thinfsi::fluid::Primitive;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void axpy(Primitive& acc, double w, const Primitive& q) {
  acc.rho += w * q.rho, acc.u += w * q.u, acc.v += w * q.v, acc.p += w * q.p;
}

constexpr int kOffsets[8][2] = {{-2, 0}, {-1, 0}, {1, 0}, {2, 0}, {0, -2}, {0, -1}, {0, 1}, {0, 2}};

}  // namespace

GhostFluid::GhostFluid(const thinfsi::fluid::Solver& solver, const Rod& rod, GhostOptions options)
    : solver_(solver), options_(options) {
  if (!(options_.band_cells >= 3.0))
    throw std::invalid_argument("ghost: band_cells " + std::to_string(options_.band_cells) +
                                " is too narrow; the MUSCL stencil needs at least 3");
  if (options_.order != 1 && options_.order != 2)
    throw std::invalid_argument("ghost: order " + std::to_string(options_.order) +
                                " is not 1 (constant extrapolation) or 2 (linear)");
  const auto t0 = Clock::now();
  place(rod);
  timers_.build += seconds_since(t0);
}

void GhostFluid::place(const Rod& rod, const CellBox& start) {
  const thinfsi::fluid::Grid& g = solver_.grid();
  const thinfsi::fluid::Extent& e = solver_.state().ext;
  const double radius = 0.5 * rod.thickness + options_.band_cells * std::max(g.dx, g.dy);
  CellBox window = band_window(g, e, radius, own_block());
  if (start.i1 > start.i0 && start.j1 > start.j0)  // the smallest box that holds both
    window = {std::min(window.i0, start.i0), std::max(window.i1, start.i1),
              std::min(window.j0, start.j0), std::max(window.j1, start.j1)};
  for (tries_ = 1;; ++tries_) {
    band_.build(g, e, rod, options_.band_cells, window);
    rebuild();
    const CellBox wider = needed_window();
    if (wider == band_.window()) return keep_closure();
    window = wider;
  }
}

CellBox GhostFluid::own_block() const {
  return {solver_.col_begin(), solver_.col_end(), solver_.row_begin(), solver_.row_end()};
}

// Orders each side's ghost cells causally and finds the cells whose stencils need ghosts.
void GhostFluid::rebuild() {
  const auto& cells = band_.cells();
  const std::size_t n = cells.size();
  // Each gather writes real_ whole, and each extrapolation every ghost value the block reads (on
  // a block's window, its closure's: keep_closure()), so these are only sized here, not cleared;
  // order 1 never writes the normal derivatives (zero), order 2 starts them from zero.
  real_.resize(n), gplus_.resize(n), gminus_.resize(n);
  solved_for_ = 0;  // no ghost values yet on this band
  if (options_.order == 2)
    dplus_.assign(n, {}), dminus_.assign(n, {});
  else
    dplus_.resize(n), dminus_.resize(n);
  const thinfsi::fluid::Grid& g = band_.grid();
  for (int s : {1, -1}) {
    std::vector<Upwind>& order = s > 0 ? order_plus_ : order_minus_;
    std::vector<int>& at = s > 0 ? at_plus_ : at_minus_;
    order.clear(), at.assign(n, -1);
    std::vector<KeyPair>& keys = sort_keys_;
    keys.clear();
    for (std::size_t b = 0; b < n; ++b)
      if (!real_on(b, s)) {
        // psi_s: distance measured positive towards side s; information travels down psi_s
        const double psi = (cells[b].sign == s ? 1.0 : -1.0) * cells[b].dist;
        keys.emplace_back(-psi, int(b));
      }
    sort_keys(keys, sort_scratch_, sort_counts_);  // as std::sort of the pairs
    for (const auto& [key, b] : keys) {
      const BandCell& c = cells[std::size_t(b)];
      const double side = c.sign == s ? 1.0 : -1.0;
      const double gx = side * c.dir.x, gy = side * c.dir.y;  // grad psi_s: towards the source
      Upwind u;
      u.self = b;
      if (gx != 0) u.nx = band_.find(c.i + (gx > 0 ? 1 : -1), c.j), u.wx = std::abs(gx) / g.dx;
      if (gy != 0) u.ny = band_.find(c.i, c.j + (gy > 0 ? 1 : -1)), u.wy = std::abs(gy) / g.dy;
      at[std::size_t(b)] = int(order.size());
      order.push_back(u);
    }
  }
  // The fixes and covered cells of the own block only (the whole grid on one process).
  fixes_.clear(), covered_.clear();
  fix_of_.assign(n, -1);
  const CellBox own = own_block();
  const double hr = 0.5 * band_.rod().thickness, far = 2 * std::max(g.dx, g.dy) * (1 + 1e-9);
  const double reach = hr * (1 + 1e-9);
  for (std::size_t b = 0; b < n; ++b) {
    const BandCell& c = cells[b];
    if (!own.contains(c.i, c.j)) continue;
    if (c.covered()) {
      covered_.push_back(int(b));
      continue;
    }
    // The stencil's cells lie within len <= 2 h of c along an axis, and a centre's distance from
    // the centerline changes by at most that between them: farther than h_s / 2 + 2 h (and a
    // margin for the distances' rounding), no cell of it is covered or near the rod, no fix.
    if (c.dist > hr + far) continue;
    Fix f;
    f.i = c.i, f.j = c.j, f.side = c.sign;
    bool any = false;
    const Vec2 pc{g.xc(c.i), g.yc(c.j)};
    for (int k = 0; k < 8; ++k) {
      const int m = band_.find(c.i + kOffsets[k][0], c.j + kOffsets[k][1]);
      f.sub[k] = -1;
      if (m < 0) continue;
      const BandCell& cm = cells[std::size_t(m)];
      // A point of the segment c-m at t from c and len - t from m is at least c.dist - t and
      // cm.dist - (len - t) from the centerline (the distance is 1-Lipschitz; a band cell's is
      // to the whole centerline), so at least (c.dist + cm.dist - len) / 2: farther than h_s / 2
      // (with the margin of crosses_near for rounding), the segment cannot reach the rod.
      const double len = std::abs(kOffsets[k][0]) * g.dx + std::abs(kOffsets[k][1]) * g.dy;
      const bool near = c.dist + cm.dist - len <= 2 * reach;
      if (cm.covered() ||
          (near && band_.crosses_near(pc, {g.xc(cm.i), g.yc(cm.j)}, c.seg, cm.seg))) {
        f.sub[k] = m;
        any = true;
      }
    }
    if (any) fix_of_[b] = int(fixes_.size()), fixes_.push_back(f);
  }
  // The four faces of each corrected cell as flux jobs. Two cells of one side with no crossing
  // between them see the same four stencil values at their common face (the stencil is a
  // straight line), so their face flux is computed once: a face is shared by its two cells
  // alone, so the job of a cell's face is its neighbour's across it (a fix made before it) when
  // that one has the same side and the same stencil values, else a new one.
  jobs_.clear(), slopes_.clear();
  for (Fix& f : fixes_)
    std::fill(f.face, f.face + 4, -1);
  // The slope of a stencil cell P along dir, one side's view, is taken by the jobs of the faces
  // on either side of P, so by the fixes of P and of its two neighbours along dir: the slope is
  // one of theirs made before when it has the same side and stencil values, else a new one.
  auto slope_of = [&](const FaceJob& job, int q) {  // slope of stencil cell q (1 or 2)
    const int dir = job.dir, pi = job.i + (dir == 0 ? q : 0), pj = job.j + (dir == 1 ? q : 0);
    for (int off = -1; off <= 1; ++off) {
      const int m = band_.find(pi + (dir == 0 ? off : 0), pj + (dir == 1 ? off : 0));
      const int o = m >= 0 ? fix_of_[std::size_t(m)] : -1;
      if (o < 0 || fixes_[std::size_t(o)].side != job.side) continue;
      for (int plus = 0; plus < 2; ++plus) {
        const int k = fixes_[std::size_t(o)].face[2 * dir + plus];
        if (k < 0) continue;
        const FaceJob& other = jobs_[std::size_t(k)];
        const int r = dir == 0 ? pi - other.i : pj - other.j;  // P in the other's stencil
        if ((r == 1 || r == 2) && std::equal(job.sub + q - 1, job.sub + q + 2, other.sub + r - 1))
          return other.slope[r - 1];
      }
    }
    SlopeJob sj;
    sj.dir = dir, sj.side = job.side, sj.i = pi, sj.j = pj;
    for (int r = 0; r < 3; ++r)
      sj.sub[r] = job.sub[q - 1 + r];
    slopes_.push_back(sj);
    return int(slopes_.size()) - 1;
  };
  for (std::size_t fi = 0; fi < fixes_.size(); ++fi) {
    Fix& f = fixes_[fi];
    for (int k = 0; k < 4; ++k) {
      const int dir = k / 2, plus = k % 2;
      FaceJob job;
      job.dir = dir, job.side = f.side;
      // stencil of the face: offsets -2..+1 (face - 1/2) or -1..+2 (face + 1/2) along dir
      const int first = plus ? -1 : -2;
      job.i = f.i + (dir == 0 ? first : 0), job.j = f.j + (dir == 1 ? first : 0);
      for (int q = 0; q < 4; ++q) {
        const int off = first + q;  // offset of stencil cell q from the cell
        job.sub[q] = off == 0 ? -1 : f.sub[4 * dir + (off < 0 ? off + 2 : off + 1)];
      }
      const int step = plus ? 1 : -1;  // the cell across the face, its face k ^ 1
      const int m = band_.find(f.i + (dir == 0 ? step : 0), f.j + (dir == 1 ? step : 0));
      const int o = m >= 0 ? fix_of_[std::size_t(m)] : -1;
      int at = -1;
      if (o >= 0 && std::size_t(o) < fi && fixes_[std::size_t(o)].side == f.side) {
        const int shared = fixes_[std::size_t(o)].face[k ^ 1];
        const FaceJob& other = jobs_[std::size_t(shared)];
        if (std::equal(job.sub, job.sub + 4, other.sub)) at = shared;
      }
      if (at < 0) {
        job.slope[0] = slope_of(job, 1), job.slope[1] = slope_of(job, 2);
        at = int(jobs_.size());
        jobs_.push_back(job);
      }
      f.face[k] = at;
    }
  }
  job_flux_.assign(jobs_.size(), {});
}

void GhostFluid::extrapolate_side(int s, std::vector<Primitive>& gv) {
  const auto& cells = band_.cells();
  const std::size_t n = cells.size();
  done_.assign(n, 0);
  for (std::size_t b = 0; b < n; ++b)
    if (real_on(b, s)) gv[b] = real_[b], done_[b] = 1;
  // Eq. (22) at steady state, N . grad q = 0, with upwind differences along N:
  //   |N_x| (q - q_x,up) / dx + |N_y| (q - q_y,up) / dy = 0,
  // solved cell by cell in order of decreasing psi_s, so each cell's upwind neighbours are
  // final when it is reached (one ordered sweep is the converged pseudo-time solution); cells
  // with no upwind neighbour as in ordered_sweep.
  ordered_sweep(
      s, gv,
      [&](int self, const UpwindTerm* terms, int count) {
        Primitive acc{};
        double w = 0;
        for (int k = 0; k < count; ++k)
          axpy(acc, terms[k].w, gv[std::size_t(terms[k].m)]), w += terms[k].w;
        const double iw = 1.0 / w;
        gv[std::size_t(self)] = {acc.rho * iw, acc.u * iw, acc.v * iw, acc.p * iw};
      },
      [](int) {});
  const std::vector<Upwind>& order = s > 0 ? order_plus_ : order_minus_;
  // Eq. (23): v_ghost = (2 v_S . n - v_F . n) n + (v_F . t) t = v_F - 2 ((v_F - v_S) . n) n,
  // with n the level-set normal (eq. 24) and v_S the rod's velocity at the closest point.
  const Rod& rod = band_.rod();
  for (const Upwind& u : order) {
    const BandCell& c = cells[std::size_t(u.self)];
    Primitive& q = gv[std::size_t(u.self)];
    const Vec2 vs = rod.velocity_at(std::size_t(c.seg), c.s);
    const double rel = (q.u - vs.x) * c.dir.x + (q.v - vs.y) * c.dir.y;
    q.u -= 2.0 * rel * c.dir.x, q.v -= 2.0 * rel * c.dir.y;
  }
}

void GhostFluid::extrapolate(int s) {
  if (options_.order == 2)
    extrapolate_side_linear(s, s > 0 ? gplus_ : gminus_, s > 0 ? dplus_ : dminus_);
  else
    extrapolate_side(s, s > 0 ? gplus_ : gminus_);
}

void GhostFluid::extrapolate_from(const std::vector<Primitive>& real) {
  real_ = real;
  extrapolate(1);
  extrapolate(-1);
  solved_for_ = 0;  // (not from a gather)
}

// The ghost values are a function of the band (its build: Band::generation, the rod and its
// velocities with it) and of the real values alone, so when a gather brings the same bits as
// those of the last extrapolation on the same band, its values stand. That is so at each step's
// first stage, whose W is the stage_primitive() of the U that the refresh after the move
// extrapolated from: one extrapolation a step fewer, the same bits.
void GhostFluid::extrapolate_gathered() {
  const std::size_t n = band_.size();
  if (solved_for_ == band_.generation() && real_.size() == n &&
      (n == 0 || std::memcmp(gathered_.data(), real_.data(), n * sizeof(Primitive)) == 0))
    return;  // (an empty band's vectors may have no storage: memcmp takes no null pointer)
  real_.swap(gathered_);
  extrapolate(1);
  extrapolate(-1);
  solved_for_ = band_.generation();
  ++timers_.solved;
}

std::array<double, 4> GhostFluid::field_value(const thinfsi::fluid::Field4& F,
                                              std::size_t b) const {
  const BandCell& c = band_.cells()[b];
  if (!F.ext.stores(c.i, c.j)) {
    if (outside_.size() < 4 * (b + 1))
      throw std::logic_error("ghost: band cell (" + std::to_string(c.i) + ", " +
                             std::to_string(c.j) +
                             ") lies outside the field's stored block, and no values for it "
                             "were shared (the team shares the band before each read)");
    return {outside_[4 * b], outside_[4 * b + 1], outside_[4 * b + 2], outside_[4 * b + 3]};
  }
  const std::size_t n = F.ext.idx(c.i, c.j);
  return {F.c[0][n], F.c[1][n], F.c[2][n], F.c[3][n]};
}

void GhostFluid::before_fluxes(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Field4& W) {
  (void)grid;
  const auto t0 = Clock::now();
  const auto& cells = band_.cells();
  gathered_.resize(cells.size());
  for (std::size_t b = 0; b < cells.size(); ++b) {
    const std::array<double, 4> w = field_value(W, b);
    gathered_[b] = {w[0], w[1], w[2], w[3]};
  }
  extrapolate_gathered();
  timers_.extrapolate += seconds_since(t0);
  ++timers_.stages;
}

void GhostFluid::refresh(const thinfsi::fluid::Field4& U) {
  const auto& cells = band_.cells();
  const double g1 = solver_.gas().gamma - 1;  // (as the solver's stages have it)
  gathered_.resize(cells.size());
  for (std::size_t b = 0; b < cells.size(); ++b) {
    const std::array<double, 4> q = field_value(U, b);
    gathered_[b] = thinfsi::fluid::stage_primitive({q[0], q[1], q[2], q[3]}, g1);
  }
  extrapolate_gathered();
}

void GhostFluid::correct_residual(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Field4& W,
                                  thinfsi::fluid::Field4& R) {
  const auto t0 = Clock::now();
  const double idx = 1.0 / grid.dx, idy = 1.0 / grid.dy;
  // MUSCL as in fluid/muscl.hpp, each distinct (cell, direction, side view) slope once:
  //   W_L = W_1 + dW_1 / 2,  W_R = W_2 - dW_2 / 2,  flux = face_flux(W_L, W_R).
  // (A solver that keeps a block of the grid has the fixes of its own cells only: rebuild().)
  // The stencils are gathered first, then the slopes and the fluxes run as the solver's vector
  // loops (Solver::limited_slopes and face_fluxes on arrays: the bits of one call each).
  const std::size_t ns = slopes_.size(), nf = jobs_.size();
  slope_in_.resize(3 * ns), slope_out_.resize(ns), face_in_.resize(2 * nf);
  Primitive *vm = slope_in_.data(), *vc = vm + ns, *vp = vc + ns;
  for (std::size_t n = 0; n < ns; ++n) {
    const SlopeJob& sj = slopes_[n];
    const std::vector<Primitive>& g = sj.side > 0 ? gplus_ : gminus_;
    Primitive* v[3] = {vm + n, vc + n, vp + n};
    for (int r = 0; r < 3; ++r) {
      const int i = sj.i + (sj.dir == 0 ? r - 1 : 0), j = sj.j + (sj.dir == 1 ? r - 1 : 0);
      *v[r] = sj.sub[r] >= 0 ? g[std::size_t(sj.sub[r])] : W.prim(i, j);
      if (sj.dir == 1) *v[r] = thinfsi::fluid::swap_uv(*v[r]);
    }
  }
  solver_.limited_slopes(vm, vc, vp, slope_out_.data(), ns);
  Primitive *left = face_in_.data(), *right = left + nf;
  for (std::size_t n = 0; n < nf; ++n) {
    const FaceJob& job = jobs_[n];
    const std::size_t a = std::size_t(job.slope[0]), b = std::size_t(job.slope[1]);
    const Primitive &wa = vc[a], &da = slope_out_[a].right, &wb = vc[b], &db = slope_out_[b].left;
    left[n] = {wa.rho + 0.5 * da.rho, wa.u + 0.5 * da.u, wa.v + 0.5 * da.v, wa.p + 0.5 * da.p};
    right[n] = {wb.rho - 0.5 * db.rho, wb.u - 0.5 * db.u, wb.v - 0.5 * db.v, wb.p - 0.5 * db.p};
  }
  solver_.face_fluxes(left, right, job_flux_.data(), nf);
  for (std::size_t n = 0; n < nf; ++n)
    if (jobs_[n].dir == 1) job_flux_[n] = thinfsi::fluid::swap_uv(job_flux_[n]);
  for (const Fix& f : fixes_) {
    const auto& F = job_flux_;
    R.set_cons(f.i, f.j,
               idx * (F[std::size_t(f.face[0])] - F[std::size_t(f.face[1])]) +
                   idy * (F[std::size_t(f.face[2])] - F[std::size_t(f.face[3])]));
  }
  for (int b : covered_) {
    const BandCell& c = band_.cells()[std::size_t(b)];
    R.set_cons(c.i, c.j, {});
  }
  timers_.fluxes += seconds_since(t0);
}

void GhostFluid::after_update(const thinfsi::fluid::Grid& grid, thinfsi::fluid::Field4& U) {
  (void)grid;
  const thinfsi::fluid::Gas& gas = solver_.gas();
  for (int b : covered_) {
    const BandCell& c = band_.cells()[std::size_t(b)];
    U.set_cons(c.i, c.j, thinfsi::fluid::to_conserved(ghost(std::size_t(b), c.sign), gas));
  }
}

void GhostFluid::move_rod(const Rod& rod, thinfsi::fluid::Field4& U) {
  const auto t0 = Clock::now();
  refresh(U);  // ghosts of the final state at the old position
  std::swap(band_, old_band_);
  std::vector<Primitive>&old_plus = old_gplus_, &old_minus = old_gminus_;  // (their memory kept)
  old_plus.swap(gplus_), old_minus.swap(gminus_);
  // The rod moved by less than a cell (dt_b): the window the last move ended with holds the
  // chains along it again but where they grew, so the widening usually stops at once instead of
  // after a doubling or more each step. Every kFreshWindow moves the window starts from the
  // block again, so that it shrinks where the rod no longer needs it.
  const bool fresh = ++moves_ % kFreshWindow == 0;
  place(rod, fresh ? CellBox{} : old_band_.window());
  // Cells the rod swept over (their side changed where the closest point is inside the rod, not
  // at a tip) or that it uncovered take the old ghost state of the side they are on now; covered
  // cells take their own side's ghost so that they stay physical.
  const thinfsi::fluid::Gas& gas = solver_.gas();
  const int last = int(rod.segments()) - 1;
  auto at_tip = [last](const BandCell& c) {
    return (c.seg == 0 && c.s <= 0.0) || (c.seg == last && c.s >= 1.0);
  };
  swept_ = 0;
  const CellBox own = own_block();  // the whole grid on one process
  for (const BandCell& c : band_.cells()) {
    if (!own.contains(c.i, c.j)) continue;
    const int ob = old_band_.find(c.i, c.j);
    if (ob < 0) continue;
    const BandCell& o = old_band_.cells()[std::size_t(ob)];
    const bool was_hidden = o.covered() || (o.sign != c.sign && !at_tip(o) && !at_tip(c));
    if (c.covered() || was_hidden) {
      const Primitive& q = c.sign > 0 ? old_plus[std::size_t(ob)] : old_minus[std::size_t(ob)];
      U.set_cons(c.i, c.j, thinfsi::fluid::to_conserved(q, gas));
      if (!c.covered()) ++swept_;
    }
  }
  timers_.build += seconds_since(t0);
}

thinfsi::fluid::Primitive GhostFluid::side_value(int i, int j, int side) const {
  const int b = band_.find(i, j);
  if (b < 0 && !solver_.state().ext.stores(i, j))
    throw std::logic_error("ghost: cell (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") is neither in the band nor in the block the solver stores");
  if (b < 0) return solver_.primitive(i, j);
  return real_on(std::size_t(b), side) ? real_[std::size_t(b)] : ghost(std::size_t(b), side);
}

FacePressures GhostFluid::face_pressures(Vec2 xq, Vec2 n) const {
  const thinfsi::fluid::Grid& g = band_.grid();
  const double hr = 0.5 * band_.rod().thickness;
  auto sample = [&](Vec2 x, int side) {
    const double fx = (x.x - g.x0) / g.dx - 0.5, fy = (x.y - g.y0) / g.dy - 0.5;
    // clamped to the block with its halo (a rod may leave the domain)
    const int ng = band_.extent().ng;
    // (clamped before the conversion: a far point's index may not fit an int)
    const int i0 = int(std::clamp(std::floor(fx), double(-ng), double(g.nx + ng - 2)));
    const int j0 = int(std::clamp(std::floor(fy), double(-ng), double(g.ny + ng - 2)));
    const double ax = std::clamp(fx - i0, 0.0, 1.0), ay = std::clamp(fy - j0, 0.0, 1.0);
    return (1 - ax) * (1 - ay) * side_value(i0, j0, side).p +
           ax * (1 - ay) * side_value(i0 + 1, j0, side).p +
           (1 - ax) * ay * side_value(i0, j0 + 1, side).p +
           ax * ay * side_value(i0 + 1, j0 + 1, side).p;
  };
  return {sample(xq + hr * n, 1), sample(xq - hr * n, -1)};
}

Vec2 GhostFluid::force(int per_cell) const {
  const Rod& rod = band_.rod();
  const double h = std::max(band_.grid().dx, band_.grid().dy);
  Vec2 f;
  for (std::size_t k = 0; k < rod.segments(); ++k) {
    const double len = norm(rod.points[k + 1] - rod.points[k]);
    const int m = std::max(2, int(std::ceil(per_cell * len / h)));
    const Vec2 n = rod.normal(k);
    for (int q = 0; q < m; ++q) {
      const FacePressures fp = load_pressures(rod.point_at(k, (q + 0.5) / m), n);
      f = f + ((fp.p_minus - fp.p_plus) * len / m) * n;
    }
  }
  return f;
}

}  // namespace thinfsi::ghost