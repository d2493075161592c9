// Flat-plate and piston drivers (see plate.hpp).
#include "ghost/plate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <utility>

#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "ghost/tip_refinement.hpp"

namespace thinfsi::ghost {
namespace {

double deg(double a) {
  return a * std::numbers::pi / 180.0;
}

struct Loads {
  double lift = 0, p_windward = 0, p_leeward = 0;
  std::vector<double> s, pw, pl, sw, sl;  // sw, sl: the samples without the tip treatment
  std::vector<int> level;                 // the refinement level each sample comes from
};

using LoadPoint = TipRefinement::LoadPoint;

// The base grid's quadrature: two points per cell along each segment.
std::vector<LoadPoint> uniform_points(const GhostFluid& gf, double h) {
  const Rod& rod = gf.rod();
  std::vector<LoadPoint> pts;
  for (std::size_t k = 0; k < rod.segments(); ++k) {
    const double len = norm(rod.points[k + 1] - rod.points[k]);
    const int m = std::max(4, 2 * int(std::ceil(len / h)));
    for (int q = 0; q < m; ++q) {
      const double s = (q + 0.5) / m;
      pts.push_back({rod.point_at(k, s), rod.normal(k), len / m, s, &gf, 0});
    }
  }
  return pts;
}

// Lift = integral over the rod of (p_minus - p_plus) n_y ds by the midpoint rule at `pts`;
// plateaus: mean p over the middle half of the chord, on the windward face `windward` (+1: the
// rod's + face) and the other one.
// `normal_to_stream`: the lift's direction, (0, 1) for the horizontal stream.
Loads plate_loads(const std::vector<LoadPoint>& pts, double p_inf, int windward,
                  Vec2 normal_to_stream = {0, 1}) {
  Loads L;
  double sum_w = 0, sum_l = 0, weight = 0;
  for (const LoadPoint& q : pts) {
    const FacePressures fp = q.ghost->load_pressures(q.x, q.n);
    L.lift += (fp.p_minus - fp.p_plus) * dot(q.n, normal_to_stream) * q.weight;
    const double pw = windward > 0 ? fp.p_plus : fp.p_minus;
    const double pl = windward > 0 ? fp.p_minus : fp.p_plus;
    L.s.push_back(q.s), L.pw.push_back(pw / p_inf), L.pl.push_back(pl / p_inf);
    L.level.push_back(q.level);
    const FacePressures raw = q.ghost->face_pressures(q.x, q.n);
    L.sw.push_back((windward > 0 ? raw.p_plus : raw.p_minus) / p_inf);
    L.sl.push_back((windward > 0 ? raw.p_minus : raw.p_plus) / p_inf);
    if (q.s > 0.25 && q.s < 0.75)
      sum_w += pw * q.weight, sum_l += pl * q.weight, weight += q.weight;
  }
  L.p_windward = sum_w / weight / p_inf, L.p_leeward = sum_l / weight / p_inf;
  return L;
}

Profile row_profile(const thinfsi::fluid::Solver& solver, const GhostFluid& gf,
                    const std::function<double(double, double)>& p_exact, const std::string& name,
                    double y, double p_inf) {
  const thinfsi::fluid::Grid& g = solver.grid();
  Profile pr;
  pr.name = name;
  const int j = std::clamp(int(std::floor((y - g.y0) / g.dy)), 0, g.ny - 1);
  pr.y = g.yc(j);
  for (int i = 0; i < g.nx; ++i) {
    const int b = gf.band().find(i, j);
    const bool cov = b >= 0 && gf.band().cells()[std::size_t(b)].covered();
    pr.x.push_back(g.xc(i));
    pr.p.push_back(solver.primitive(i, j).p / p_inf);
    pr.p_exact.push_back(p_exact(g.xc(i), pr.y));
    pr.covered.push_back(cov ? 1 : 0);
  }
  return pr;
}

// The aligned plate's frame (PlateSetup::aligned): the plate of the reference turned by alpha
// about its leading edge, so that it lies along the x axis and the stream comes at alpha.
struct Frame {
  bool aligned = false;
  double c = 1, s = 0;  // cos, sin of alpha
  Vec2 le, le_ref;      // the leading edge here and in the reference's frame
  Vec2 to_reference(double x, double y) const {
    if (!aligned) return {x, y};
    const double dx = x - le.x, dy = y - le.y;
    return {le_ref.x + c * dx + s * dy, le_ref.y - s * dx + c * dy};
  }
  thinfsi::fluid::Primitive from_reference(const thinfsi::fluid::PlateExact::State& q) const {
    if (!aligned) return {q.rho, q.u, q.v, q.p};
    return {q.rho, c * q.u - s * q.v, s * q.u + c * q.v, q.p};
  }
};

// The plate as PlateSetup gives it before any turning (nose up or down in a horizontal stream).
Rod reference_rod(const PlateSetup& s) {
  PlateSetup t = s;
  t.aligned = false;
  return plate_rod(t);
}

}  // namespace

thinfsi::fluid::PlateReference plate_reference_of(const PlateSetup& s) {
  const Rod rod = reference_rod(s);
  return thinfsi::fluid::plate_reference(s.mach, s.gamma, rod.points[0].x, rod.points[0].y,
                                         rod.points[1].x, rod.points[1].y);
}

Rod plate_rod(const PlateSetup& s) {
  const double t = std::tan(deg(s.alpha_deg));
  const double h = std::max(1.7 / s.nx, 1.0 / s.ny);
  Rod rod;
  const double dy = s.shift_y * h;
  rod.points = {{0.35, 0.5 + 0.5 * t + dy}, {1.35, 0.5 - 0.5 * t + dy}};
  if (s.aligned)  // the same plate along the x axis: its length is the chord / cos(alpha)
    rod.points = {{0.35, 0.5 + dy}, {0.35 + 1.0 / std::cos(deg(s.alpha_deg)), 0.5 + dy}};
  if (s.reverse_nodes) std::swap(rod.points[0], rod.points[1]);
  rod.velocity = {{0, 0}, {0, 0}};
  rod.thickness = s.thickness_cells * h;
  return rod;
}

namespace {

// Sums of the loads over the checks, for PlateSetup::average_from.
struct LoadMeans {
  int n = 0;
  double lift = 0, pw = 0, pl = 0;
  std::vector<double> fpw, fpl, fsw, fsl;
  void add(const Loads& L) {
    if (n == 0) fpw.assign(L.pw.size(), 0.0), fpl = fsw = fsl = fpw;
    ++n, lift += L.lift, pw += L.p_windward, pl += L.p_leeward;
    for (std::size_t i = 0; i < fpw.size(); ++i)
      fpw[i] += L.pw[i], fpl[i] += L.pl[i], fsw[i] += L.sw[i], fsl[i] += L.sl[i];
  }
  void finish(PlateResult& r) const {
    r.averaged_checks = n;
    if (n == 0) return;
    const double inv = 1.0 / n;
    r.lift_mean = lift * inv, r.p_windward_mean = pw * inv, r.p_leeward_mean = pl * inv;
    auto scaled = [inv](std::vector<double> v) {
      for (double& x : v)
        x *= inv;
      return v;
    };
    r.face_mean_p_windward = scaled(fpw), r.face_mean_p_leeward = scaled(fpl);
    r.face_mean_sample_windward = scaled(fsw), r.face_mean_sample_leeward = scaled(fsl);
  }
};

}  // namespace

PlateResult run_plate(const PlateSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  PlateResult r;
  r.setup = s;
  thinfsi::fluid::Grid grid;
  grid.nx = s.nx, grid.ny = s.ny + s.extra_below, grid.dx = 1.7 / s.nx, grid.dy = 1.0 / s.ny;
  grid.y0 = -s.extra_below * grid.dy;
  thinfsi::fluid::Gas gas;
  gas.gamma = s.gamma;
  const double p_inf = 1.0 / s.gamma;
  const double a = deg(s.alpha_deg);
  Frame frame;
  if (s.aligned) frame.aligned = true, frame.c = std::cos(a), frame.s = std::sin(a);
  const thinfsi::fluid::Primitive inflow{1.0, s.mach * frame.c, s.mach * frame.s, p_inf};
  thinfsi::fluid::Boundaries bc;
  bc.left.kind = thinfsi::fluid::BcKind::kInflow, bc.left.inflow = inflow;
  bc.right.kind = bc.bottom.kind = bc.top.kind = thinfsi::fluid::BcKind::kOutflow;
  if (s.aligned && s.alpha_deg != 0) {  // the stream also enters through the bottom or the top
    thinfsi::fluid::SideBc& in = s.alpha_deg > 0 ? bc.bottom : bc.top;
    in.kind = thinfsi::fluid::BcKind::kInflow, in.inflow = inflow;
  }
  thinfsi::fluid::SolverOptions opt;
  opt.flux = s.flux, opt.cfl = s.cfl, opt.threads = s.threads;
  opt.limiter = s.limiter, opt.time_integrator = s.integrator;
  thinfsi::fluid::Solver solver(grid, gas, bc, opt);
  const Rod rod = plate_rod(s);
  r.exact = plate_reference_of(s);
  {
    const Rod ref = reference_rod(s);
    const bool le_first = !s.reverse_nodes;
    frame.le = le_first ? rod.points[0] : rod.points[1];
    frame.le_ref = le_first ? ref.points[0] : ref.points[1];
  }
  r.exact_start = s.exact_start && r.exact.attached;  // no exact waves to start from otherwise
  const std::function<thinfsi::fluid::Primitive(double, double)> initial = [&](double x, double y) {
    if (!r.exact_start) return inflow;
    const Vec2 xr = frame.to_reference(x, y);
    return frame.from_reference(r.exact.state(xr.x, xr.y));
  };
  const std::function<double(double, double)> p_exact = [&](double x, double y) {
    if (!r.exact.attached) return std::nan("");
    const Vec2 xr = frame.to_reference(x, y);
    return r.exact.pressure(xr.x, xr.y);
  };
  solver.set_initial(initial);
  GhostOptions gopt = ghost_options_of_order(s.ghost_order);
  gopt.band_cells = s.band_cells;
  if (s.tip_cells >= 0) gopt.tip_cells = s.tip_cells;
  if (s.tip_growth_cells >= 0) gopt.tip_growth_cells = s.tip_growth_cells;
  if (s.tip_growth_power >= 0) gopt.tip_growth_power = s.tip_growth_power;
  if (s.tip_constant_cells >= 0) gopt.tip_constant_cells = s.tip_constant_cells;
  const bool refined = s.refinement.levels != 0;
  if (refined) gopt.tip_cells = 0;  // the levels resolve the tips instead
  GhostFluid gf(solver, rod, gopt);
  solver.set_stage_hook(&gf);
  const double h = std::max(grid.dx, grid.dy);
  std::unique_ptr<TipRefinement> amr;
  if (refined) {
    TipRefinementOptions ro = s.refinement;
    ro.thickness_cells = s.thickness_cells;
    amr = std::make_unique<TipRefinement>(solver, gf, rod, gopt, ro, initial);
    r.levels = amr->levels(), r.finest_h = amr->finest_spacing();
    r.refined_cells = amr->refined_cells();
  }
  auto refresh = [&] {
    if (amr)
      amr->refresh();
    else
      gf.refresh(solver.state());
  };
  auto points = [&] { return amr ? amr->load_points() : uniform_points(gf, h); };
  // the lift: the force normal to the stream, per unit of the chord's projection on the stream
  // (along x for the horizontal stream); the aligned plate's projection is its length cos alpha
  const Vec2 lift_dir{-frame.s, frame.c};
  r.tip_window_cells = gf.tip_window() / h;
  r.lift_exact = r.exact.lift;  // NaN without an attached-shock reference

  double t_check = s.check_interval;
  const std::size_t lag = std::size_t(std::max(1.0, std::round(s.window / s.check_interval)));
  int quiet = 0;
  Loads loads;
  LoadMeans mean;
  while (solver.time() < s.max_time) {
    const double dt = std::min(solver.stable_dt(), t_check - solver.time() + 1e-14);
    if (amr)
      amr->step(dt);
    else
      solver.step(dt);
    if (solver.time() + 1e-12 >= t_check) {
      refresh();
      loads = plate_loads(points(), p_inf, r.exact.windward_face, lift_dir);
      const double t = solver.time();
      r.lift_history_t.push_back(t), r.lift_history.push_back(loads.lift);
      r.windward_history.push_back(loads.p_windward);
      r.leeward_history.push_back(loads.p_leeward);
      if (s.average_from >= 0 && t + 1e-12 >= s.average_from) mean.add(loads);
      if (s.on_check) s.on_check(t, loads.lift, loads.p_windward, loads.p_leeward);
      const std::size_t n = r.lift_history.size();
      if (n > lag) {
        const double dl = loads.lift - r.lift_history[n - 1 - lag];
        const double dtw = t - r.lift_history_t[n - 1 - lag];
        r.rate = std::abs(dl) / (std::abs(loads.lift) * dtw);
        quiet = r.rate < s.tol ? quiet + 1 : 0;
      }
      t_check += s.check_interval;
      if (t >= s.min_time && quiet >= s.checks) {
        r.steady = true;
        break;
      }
    }
  }
  refresh();
  loads = plate_loads(points(), p_inf, r.exact.windward_face, lift_dir);
  r.lift = loads.lift;
  r.lift_error_pct = 100.0 * std::abs(r.lift - r.lift_exact) / std::abs(r.lift_exact);
  r.p_windward = loads.p_windward, r.p_leeward = loads.p_leeward;
  r.face_s = loads.s, r.face_p_windward = loads.pw, r.face_p_leeward = loads.pl;
  r.face_sample_windward = loads.sw, r.face_sample_leeward = loads.sl;
  r.face_level = loads.level;
  mean.finish(r);
  r.steps = solver.steps(), r.time = solver.time();
  r.band_size = gf.band().size(), r.corrected = gf.corrected_cells(),
  r.covered = gf.covered_cells();
  r.band_seconds = gf.timers().extrapolate + gf.timers().fluxes + gf.timers().build;
  if (amr) r.band_seconds += amr->band_seconds();
  amr.reset();  // the base's own hook back
  r.profiles.push_back(row_profile(solver, gf, p_exact, "center", 0.5, p_inf));
  r.profiles.push_back(row_profile(solver, gf, p_exact, "above_le", rod.points[0].y + h, p_inf));
  r.profiles.push_back(row_profile(solver, gf, p_exact, "below_te", rod.points[1].y - h, p_inf));
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const thinfsi::fluid::Primitive w = solver.primitive(i, j);
      r.field_p.push_back(w.p / p_inf);
      r.field_mach.push_back(std::hypot(w.u, w.v) / gas.sound_speed(w.rho, w.p));
    }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
// x where p falls through p_mid, scanning the row leftwards from the right boundary.
double shock_position(const thinfsi::fluid::Solver& solver, int j, double p_mid) {
  const thinfsi::fluid::Grid& g = solver.grid();
  for (int i = g.nx - 2; i >= 0; --i) {
    const double pa = solver.primitive(i, j).p, pb = solver.primitive(i + 1, j).p;
    if (pa >= p_mid && pb < p_mid) return g.xc(i) + g.dx * (pa - p_mid) / (pa - pb);
  }
  return g.x0;
}
}  // namespace

PistonResult run_piston(const PistonSetup& s) {
  PistonResult r;
  thinfsi::fluid::Grid grid;
  grid.nx = s.nx, grid.ny = s.ny, grid.dx = 1.0 / s.nx, grid.dy = grid.dx;
  thinfsi::fluid::Gas gas;
  gas.gamma = s.gamma;
  const double p0 = 1.0 / s.gamma;
  const thinfsi::fluid::Primitive rest{1.0, 0.0, 0.0, p0};
  thinfsi::fluid::Boundaries bc;
  bc.left.kind = bc.right.kind = thinfsi::fluid::BcKind::kOutflow;
  bc.bottom.kind = bc.top.kind = thinfsi::fluid::BcKind::kPeriodic;
  thinfsi::fluid::SolverOptions opt;
  opt.flux = s.flux, opt.cfl = s.cfl, opt.threads = s.threads;
  thinfsi::fluid::Solver solver(grid, gas, bc, opt);
  solver.set_initial([&](double, double) { return rest; });
  const double ly = s.ny * grid.dy, h = grid.dx;
  // node 0 on top, node 1 below: tangent -y, positive normal +x (the shocked side is +)
  Rod rod;
  rod.points = {{s.x_start, ly + 0.5}, {s.x_start, -0.5}};
  rod.velocity = {{s.up, 0}, {s.up, 0}};
  rod.thickness = s.thickness_cells * h;
  GhostFluid gf(solver, rod, ghost_options_of_order(s.ghost_order));
  solver.set_stage_hook(&gf);
  r.speed_exact = thinfsi::fluid::piston_shock_speed(s.up, 1.0, s.gamma);
  r.p_shocked_exact = p0 + 1.0 * r.speed_exact * s.up;
  const double p_mid = 0.5 * (p0 + r.p_shocked_exact);
  double x_half = 0, t_half = 0;
  bool have_half = false;
  double xp = s.x_start;
  while (solver.time() < s.t_end - 1e-14) {
    const double target = have_half ? s.t_end : 0.5 * s.t_end;
    const double dt_b = h / s.up;  // eq. (27): the rod crosses at most one cell per step
    const double dt = std::min({solver.stable_dt(), dt_b, target - solver.time()});
    solver.step(dt);
    xp += s.up * dt;
    rod.points[0].x = rod.points[1].x = xp;
    gf.move_rod(rod, solver.state());
    r.swept += gf.swept_cells();
    if (!have_half && solver.time() >= 0.5 * s.t_end - 1e-14) {
      x_half = shock_position(solver, s.ny / 2, p_mid), t_half = solver.time(), have_half = true;
    }
  }
  const double x_end = shock_position(solver, s.ny / 2, p_mid);
  r.speed = (x_end - x_half) / (solver.time() - t_half);
  // shocked pressure: mean between the piston and the shock, away from both
  const double xa = xp + 0.25 * (x_end - xp), xb = xp + 0.75 * (x_end - xp);
  double sum = 0;
  int n = 0;
  for (int i = 0; i < grid.nx; ++i)
    if (grid.xc(i) > xa && grid.xc(i) < xb) sum += solver.primitive(i, s.ny / 2).p, ++n;
  r.p_shocked = n > 0 ? sum / n : 0;
  r.piston_x = xp, r.steps = solver.steps();
  return r;
}

}  // namespace thinfsi::ghost