#include "fluid_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "checkpoint.hpp"

namespace thinfsi::fluid_service {
namespace coupling = thinfsi::coupling;

namespace {

thinfsi::ghost::Rod to_rod(const coupling::InterfaceGeometry& g) {
  if (g.points.size() % 2 != 0 || g.points.size() < 4)
    throw coupling::ModelError(
        coupling::ErrorCode::invalid_argument,
        "interface: points must hold x, y pairs of at least two points (got " +
            std::to_string(g.points.size()) + " numbers)");
  if (!g.velocities.empty() && g.velocities.size() != g.points.size())
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               "interface: velocities must be empty or one (vx, vy) per point");
  for (const std::vector<double>* v : {&g.points, &g.velocities})
    for (std::size_t k = 0; k < v->size(); ++k)
      if (!std::isfinite((*v)[k]))
        throw coupling::ModelError(
            coupling::ErrorCode::invalid_argument,
            "interface: " + std::string(v == &g.points ? "point" : "velocity") + " value " +
                std::to_string(k) + " is " + std::to_string((*v)[k]) +
                "; every coordinate and velocity must be finite (the fluid is unchanged)");
  if (!std::isfinite(g.thickness))
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               "interface: the thickness is not finite (the fluid is unchanged)");
  thinfsi::ghost::Rod rod;
  for (std::size_t k = 0; k + 1 < g.points.size(); k += 2)
    rod.points.push_back({g.points[k], g.points[k + 1]});
  for (std::size_t k = 0; k + 1 < g.velocities.size(); k += 2)
    rod.velocity.push_back({g.velocities[k], g.velocities[k + 1]});
  rod.thickness = g.thickness;
  try {
    rod.check();
  } catch (const std::invalid_argument& e) {
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               std::string("interface: ") + e.what());
  }
  return rod;
}

// What this process stores: the whole grid, or its block of a team of several and the halo.
thinfsi::fluid::Extent storage_of(const thinfsi::fluid::Grid& g, const Team* team) {
  if (!team || team->size() < 2) return {g.nx, g.ny, thinfsi::fluid::kHalo};
  return thinfsi::fluid::Extent::block(g.nx, g.ny, thinfsi::fluid::kHalo, team->col_begin(),
                                       team->col_end(), team->row_begin(), team->row_end());
}

}  // namespace

CoupledFluid::CoupledFluid(const thinfsi::fluid_app::FluidSetup& setup, Team* team)
    : setup_(setup),
      solver_(setup.grid, setup.gas, setup.boundaries, setup.options, storage_of(setup.grid, team)),
      rods_(solver_, thinfsi::ghost::ghost_options_of_order(setup.ghost_order)),
      team_(team) {
  solver_.set_initial(setup.initial);  // every stored cell, the halo's interior cells too
  if (shared())
    solver_.set_block(team->row_begin(), team->row_end(), team->col_begin(), team->col_end(),
                      team->exchange());
  if (!setup.obstacles.empty()) {
    walls_.emplace(solver_,
                   thinfsi::fluid::SolidCells(setup.grid, setup.boundaries, setup.obstacles));
    walls_->set_solid_state(solver_.state());
    attach_hooks();
  }
}

void CoupledFluid::attach_hooks() {
  if (!walls_) {  // the rods alone: their hook as it always was
    solver_.set_stage_hook(&rods_);
    return;
  }
  // The rods' hook first; the walls then redo the cells next to an obstacle, seeing every rod
  // through the ghost fluid's view (a rod clamped on an obstacle, several rods among obstacles).
  hooks_ = thinfsi::fluid::StageHooks();
  if (rods_.size()) {
    if (!view_) view_ = std::make_unique<thinfsi::ghost::GhostFluidsStencilView>(rods_);
    hooks_.add(&rods_);
  }
  walls_->set_view(rods_.size() ? view_.get() : nullptr);
  hooks_.add(&*walls_);
  solver_.set_stage_hook(&hooks_);
}

std::vector<SharedBand> CoupledFluid::bands() {
  std::vector<SharedBand> b;
  for (std::size_t k = 0; k < rods_.size(); ++k)
    b.push_back({&rods_[k].band(), &rods_[k].outside_values()});
  return b;
}

void CoupledFluid::share_bands() {
  if (!shared()) return;
  for (std::size_t k = 0; k < rods_.size(); ++k)  // the bands do not overlap: any order
    team_->share_band(rods_[k].band(), solver_.state(), rods_[k].outside_values());
}

coupling::SolverInfo CoupledFluid::info() const {
  coupling::SolverInfo i;
  i.role = coupling::Role::fluid;
  i.name = "thinfsi-fluid";
  i.version = "0.1.0";
  i.capabilities = {
      "ghost_fluid", "output", "checkpoint",
      std::string("flux:") + std::string(thinfsi::fluid::flux_name(setup_.options.flux))};
  const thinfsi::fluid::Grid& g = solver_.grid();
  i.fluid = coupling::FluidGridInfo{g.dx, g.dy, g.nx, g.ny, g.x0, g.y0};
  return i;
}

// Rod `geometry.rod` at t_n: the first SET_INTERFACE of a rod adds it (rods are numbered from 0
// in the order they first come), a later one moves it. A rod whose band would share a cell with
// another's is refused and the flow left as it was (docs/method.md section 3, "Several rods").
void CoupledFluid::set_interface(const coupling::InterfaceGeometry& geometry) {
  const thinfsi::ghost::Rod rod = to_rod(geometry);
  if (geometry.rod < 0 || std::size_t(geometry.rod) > rods_.size())
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               "interface: rod " + std::to_string(geometry.rod) +
                                   " given, but the fluid has " + std::to_string(rods_.size()) +
                                   " rods; a new rod takes the next number, " +
                                   std::to_string(rods_.size()) + " (the fluid is unchanged)");
  const std::size_t k = std::size_t(geometry.rod);
  const bool first = rods_.size() == 0;
  try {
    rods_.set_rod(k, rod, solver_.state());  // a rod at rest where it was keeps its band
  } catch (const thinfsi::ghost::BandsOverlap& e) {
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               std::string("interface: ") + e.what());
  }
  if (first) attach_hooks();
  if (shared()) team_->set_bands(bands());  // every rod's band rides with each stage
  // The halo as the boundaries make it from the flow at t_n (before the first step it is unset):
  // a rod that meets a side samples its pressures there.
  thinfsi::fluid::fill_halo(setup_.boundaries, setup_.gas, solver_.state());
  share_bands();  // the bands' cells, halo ones too, from the ranks that own them
  rods_[k].refresh(solver_.state());  // pressures() sees the flow at t_n
}

double CoupledFluid::stable_dt() {
  // cfl / rate falls as the rate grows, so the smallest block's step is cfl / (largest rate)
  return shared() ? -team_->max(-solver_.stable_dt()) : solver_.stable_dt();
}

// The query's rod and points, checked against the rods (the session checks the rest).
const thinfsi::ghost::GhostFluid& CoupledFluid::queried_rod(
    const coupling::PressureQuery& q) const {
  if (rods_.size() == 0)
    throw coupling::ModelError(coupling::ErrorCode::protocol_violation,
                               "pressure requested before any SET_INTERFACE: the fluid has no rod");
  if (q.rod < 0 || std::size_t(q.rod) >= rods_.size())
    throw coupling::ModelError(
        coupling::ErrorCode::invalid_argument,
        "pressure request for rod " + std::to_string(q.rod) + ", but the fluid has rods 0 to " +
            std::to_string(rods_.size() - 1) + " (SET_INTERFACE gives a rod before its pressures)");
  if (q.points.size() != q.normals.size() || q.points.size() % 2 != 0)
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                               "pressure request: points and normals must be (x, y) pairs of equal "
                               "count");
  for (const auto* values : {&q.points, &q.normals}) {
    for (std::size_t k = 0; k < values->size(); ++k) {
      if (!std::isfinite((*values)[k]))
        throw coupling::ModelError(coupling::ErrorCode::invalid_argument,
                                   std::string("pressure request: ") +
                                       (values == &q.points ? "points" : "normals") + "[" +
                                       std::to_string(k) + "] = " + std::to_string((*values)[k]) +
                                       "; every point and normal must be finite");
    }
  }
  return rods_[std::size_t(q.rod)];
}

coupling::Pressures CoupledFluid::pressures(const coupling::PressureQuery& q) {
  const thinfsi::ghost::GhostFluid& ghost = queried_rod(q);
  if (shared()) {
    std::vector<int> owners;
    const std::vector<double> mine = own_samples(ghost, q, owners);
    return pressures_of(team_->gather_items(mine, owners, 2, nullptr));
  }
  coupling::Pressures p;
  const std::size_t n = q.points.size() / 2;
  p.p_plus.resize(n), p.p_minus.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const thinfsi::ghost::FacePressures f = ghost.load_pressures(
        {q.points[2 * k], q.points[2 * k + 1]}, {q.normals[2 * k], q.normals[2 * k + 1]});
    p.p_plus[k] = f.p_plus, p.p_minus[k] = f.p_minus;
  }
  return p;
}

// The rank whose block holds a point samples it (p_plus, p_minus); `owners` gets every point's.
std::vector<double> CoupledFluid::own_samples(const thinfsi::ghost::GhostFluid& ghost,
                                              const coupling::PressureQuery& q,
                                              std::vector<int>& owners) const {
  const thinfsi::fluid::Grid& g = solver_.grid();
  const std::size_t n = q.points.size() / 2;
  owners.resize(n);
  std::vector<double> mine;
  for (std::size_t k = 0; k < n; ++k) {
    // (clamped before the conversion: a far point's index may not fit an int)
    const double fx = std::floor((q.points[2 * k] - g.x0) / g.dx);
    const double fy = std::floor((q.points[2 * k + 1] - g.y0) / g.dy);
    owners[k] = team_->owner(int(std::clamp(fx, 0.0, double(g.nx - 1))),
                             int(std::clamp(fy, 0.0, double(g.ny - 1))));
    if (owners[k] != team_->rank()) continue;
    const thinfsi::ghost::FacePressures f = ghost.load_pressures(
        {q.points[2 * k], q.points[2 * k + 1]}, {q.normals[2 * k], q.normals[2 * k + 1]});
    mine.push_back(f.p_plus), mine.push_back(f.p_minus);
  }
  return mine;
}

// Rank 0's gathered (p_plus, p_minus) pairs in point order as Pressures (the others: none).
coupling::Pressures CoupledFluid::pressures_of(const std::vector<double>& pairs) {
  coupling::Pressures p;
  for (std::size_t k = 0; 2 * k < pairs.size(); ++k)
    p.p_plus.push_back(pairs[2 * k]), p.p_minus.push_back(pairs[2 * k + 1]);
  return p;
}

// On several processes the two halves are one call of the ranks (ranks.cpp) with no agreement:
// a process whose set_interface or sampling failed still takes part in the pressures' gather,
// which brings the first error to rank 0 (Team::gather_items), and no process waits on another.
coupling::Pressures CoupledFluid::set_interface_and_pressures(
    const coupling::InterfaceGeometry& geometry, const coupling::PressureQuery& q) {
  if (!shared()) return FluidModel::set_interface_and_pressures(geometry, q);
  std::exception_ptr failed;
  try {
    set_interface(geometry);
  } catch (...) {
    failed = std::current_exception();
  }
  std::vector<int> owners;
  std::vector<double> mine;
  if (!failed) try {
      coupling::pressure_request([&] {
        mine = own_samples(queried_rod(q), q, owners);
        return coupling::Pressures{};
      });
    } catch (...) {
      failed = std::current_exception();
    }
  return pressures_of(team_->gather_items(mine, owners, 2, failed));
}

coupling::StepInfo CoupledFluid::advance(double dt) {
  std::exception_ptr failed;  // (on several processes it rides to rank 0 with the row sums)
  try {
    solver_.step(dt);  // (a block that failed is back at the step's start, the others not yet)
  } catch (const thinfsi::fluid::NonPhysicalState& e) {
    failed = std::make_exception_ptr(StepRefused(
        std::string(e.what()) + " (the step is refused; the flow is unchanged)", e.stage()));
  } catch (...) {
    if (!shared()) throw;
    failed = std::current_exception();
  }
  if (shared()) return shared_step_info(failed);
  if (failed) std::rethrow_exception(failed);
  // dt_CFL of the new state rides along (the coordinator then needs no separate query), with the
  // totals and what crossed the domain boundary, for the run's conservation record.
  coupling::StepInfo info{solver_.time(), solver_.steps(), solver_.last_relative_change(),
                          solver_.stable_dt()};
  const thinfsi::fluid::Conserved total = solver_.totals(), out = solver_.last_boundary_outflow();
  info.totals = {total.rho, total.mu, total.mv, total.E};
  info.boundary_flux = {out.rho, out.mu, out.mv, out.E};
  if (probes_) record_probes(probe_pressures());
  return info;
}

// Point `from_tip` before the last of rod `rod` (the rod's points as the fluid has them: a rod
// service's nodes and element midpoints), or nothing when the fluid has no such rod yet.
std::optional<thinfsi::ghost::Vec2> CoupledFluid::rod_node(int rod, int from_tip) const {
  if (rod < 0 || std::size_t(rod) >= rods_.size()) return std::nullopt;
  const std::vector<thinfsi::ghost::Vec2>& points = rods_[std::size_t(rod)].rod().points;
  if (from_tip < 0 || std::size_t(from_tip) >= points.size())
    throw coupling::ModelError(
        coupling::ErrorCode::invalid_argument,
        "rod_probes: point " + std::to_string(from_tip) + " from the tip of rod " +
            std::to_string(rod) + ", but the fluid sees that rod with " +
            std::to_string(points.size()) + " points; give from_tip from 0 to " +
            std::to_string(points.size() - 1));
  return points[points.size() - 1 - std::size_t(from_tip)];
}

// The pressure probes' pressures in probe order: on several processes, each sampled by the
// process whose block holds its cell and gathered on rank 0 (every process calls it; the others
// get none).
std::vector<double> CoupledFluid::probe_pressures() {
  const std::vector<thinfsi::fluid_app::Probe>& probes = setup_.probes;
  std::vector<double> mine;
  std::vector<int> owners;
  for (const thinfsi::fluid_app::Probe& probe : probes) {
    if (shared()) {
      owners.push_back(team_->owner(probe.i, probe.j));
      if (owners.back() != team_->rank()) continue;
    }
    mine.push_back(solver_.primitive(probe.i, probe.j).p);
  }
  return shared() && !probes.empty() ? team_->gather_items(mine, owners, 1, nullptr) : mine;
}

// The followed nodes: the first rod's tip, then each of rod_probes, as displacements from where
// the first output saw them (a rod the fluid has not met yet: from where it first comes).
void CoupledFluid::record_probes(const std::vector<double>& pressures) {
  if (!probes_) return;
  std::vector<double> columns;
  for (std::size_t k = 0; k < follow0_.size(); ++k) {
    const auto at = k == 0
                        ? rod_node(0, 0)
                        : rod_node(setup_.rod_probes[k - 1].rod, setup_.rod_probes[k - 1].from_tip);
    if (at && !follow0_[k]) follow0_[k] = *at;
    const thinfsi::ghost::Vec2 p = at ? *at : follow0_[k].value_or(thinfsi::ghost::Vec2{});
    const thinfsi::ghost::Vec2 o = follow0_[k].value_or(p);
    columns.push_back(p.x - o.x), columns.push_back(p.y - o.y);
  }
  probes_->record(solver_.steps(), solver_.time(), pressures, columns);
  if (solver_.steps() % 100 == 0) probes_->flush();
}

void CoupledFluid::save_step() {
  std::vector<thinfsi::ghost::Rod> rods;
  for (std::size_t k = 0; k < rods_.size(); ++k)
    rods.push_back(rods_[k].rod());
  saved_ = Saved{solver_.state(), solver_.time(), solver_.steps(), std::move(rods)};
}

// Back to the kept flow; the ghost fluid method starts again from the kept rod, as after a restore
// from a checkpoint, so the next set_interface() moves the rod from there.
coupling::StepInfo CoupledFluid::repeat_step() {
  if (!saved_)
    throw coupling::ModelError(coupling::ErrorCode::protocol_violation,
                               "repeat step: the fluid kept no state (save_step first)");
  solver_.state() = saved_->flow;
  solver_.set_time(saved_->time, saved_->steps);
  if (!saved_->rods.empty()) {
    rods_.clear();
    for (std::size_t k = 0; k < saved_->rods.size(); ++k)
      rods_.set_rod(k, saved_->rods[k], solver_.state());
    attach_hooks();
    if (shared()) team_->set_bands(bands());
    share_bands();  // the band cells beyond this block's halo, of the kept flow
  }
  return {solver_.time(), solver_.steps(), 0.0, stable_dt()};
}

void CoupledFluid::undo_step() {
  solver_.undo_step();
  if (shared()) share_bands();  // (every process: those of the restored flow)
}

// What advance() returns, from every row's sums added as on one process (Team::row_sums); on rank 0
// the first process's error instead when one failed (`failed`: this one's).
coupling::StepInfo CoupledFluid::shared_step_info(std::exception_ptr failed) {
  share_bands();  // (of the step's start when it failed)
  std::vector<double> pressures;
  if (probing_) pressures = probe_pressures();  // (every process: the owners sample)
  double least = 0;  // dt_CFL: cfl / (largest rate) is the smallest block's
  if (!failed) try {
      least = solver_.stable_dt();
    } catch (...) {
      failed = std::current_exception();
    }
  const Team::RowSums sums = team_->row_sums(solver_, least, failed);
  coupling::StepInfo info{solver_.time(), solver_.steps(), 0.0, sums.least};
  if (team_->rank() == 0 && probing_) record_probes(pressures);
  if (team_->rank() != 0) return info;  // rank 0 answers the coordinator
  const double* s = sums.sums.data();   // 4 totals, sum |change|, sum rho^n, 4 outflows
  const thinfsi::fluid::Conserved total =
      solver_.grid().cell_volume() * thinfsi::fluid::Conserved{s[0], s[1], s[2], s[3]};
  const thinfsi::fluid::Conserved out =
      solver_.last_dt() * thinfsi::fluid::Conserved{s[6], s[7], s[8], s[9]};
  info.residual = solver_.steps() == 0 ? 0 : s[4] / s[5];
  info.totals = {total.rho, total.mu, total.mv, total.E};
  info.boundary_flux = {out.rho, out.mu, out.mv, out.E};
  return info;
}

std::vector<double> level_set_field(const thinfsi::fluid::Grid& grid,
                                    const thinfsi::ghost::GhostFluids& rods) {
  std::vector<double> phi(std::size_t(grid.nx) * std::size_t(grid.ny),
                          rods.size() ? rods[0].band().radius() : 1.0);
  thinfsi::ghost::Band whole;  // a process that keeps a block keeps its window of the band only
  for (std::size_t k = 0; k < rods.size(); ++k) {  // the bands do not overlap
    const thinfsi::ghost::Band* band = &rods[k].band();
    if (!(band->window() == thinfsi::ghost::CellBox{-band->extent().ng, grid.nx + band->extent().ng,
                                                    -band->extent().ng,
                                                    grid.ny + band->extent().ng})) {
      whole.build(grid, band->extent(), band->rod(), rods[k].options().band_cells);
      band = &whole;
    }
    for (const thinfsi::ghost::BandCell& c : band->cells())
      if (c.i >= 0 && c.i < grid.nx && c.j >= 0 && c.j < grid.ny)
        phi[std::size_t(c.j) * std::size_t(grid.nx) + std::size_t(c.i)] = c.sign * c.phi;
  }
  return phi;
}

// One file whatever the process count: on several, rank 0 writes it and gathers each field from
// the blocks as it comes to it (gather_field); the others give every field, whatever rank 0 meets.
void CoupledFluid::output(const coupling::Output& request) {
  using thinfsi::fluid_app::SnapshotSeries;
  // The probes start with the first output; every process samples its probes at each output
  // (the first row of probes.csv when rank 0 starts the file) and after each step from then on.
  const bool probing = !setup_.probes.empty() || !setup_.rod_probes.empty();
  const std::vector<double> pressures = probing ? probe_pressures() : std::vector<double>{};
  probing_ = probing;
  auto block_field = [&](int q) {
    return block_values([&](int i, int j) {
      return SnapshotSeries::field_value(solver_.primitive(i, j), solver_.gas(), q);
    });
  };
  if (shared() && team_->rank() != 0) {
    for (int q = 0; q < SnapshotSeries::kFields; ++q)
      team_->gather_field(block_field(q));
    return;
  }
  int gathered = 0;
  try {
    write_snapshot(
        request,
        [&](int q) {
          ++gathered;
          return team_->gather_field(block_field(q));
        },
        pressures);
  } catch (...) {
    while (shared() && gathered < SnapshotSeries::kFields)
      team_->gather_field(block_field(gathered++));
    throw;
  }
}

void CoupledFluid::write_snapshot(const coupling::Output& request,
                                  const thinfsi::fluid_app::SnapshotSeries::FieldSource& gather,
                                  const std::vector<double>& pressures) {
  // request.path is a prefix "<dir>/<name>_<index>": the snapshots go into <dir>, numbered.
  if (!snapshots_) {
    const std::filesystem::path prefix(request.path);
    const std::string dir = request.path.empty() || !prefix.has_parent_path()
                                ? setup_.output_directory
                                : prefix.parent_path().string();
    snapshots_.emplace(dir);
    if (!setup_.probes.empty() || !setup_.rod_probes.empty()) {
      // (a case without probes writes what it always did)
      std::vector<std::string> columns{"tip_dx", "tip_dy"};  // the first rod's tip
      for (const thinfsi::fluid_app::RodProbe& r : setup_.rod_probes)
        columns.push_back(r.name + "_dx"), columns.push_back(r.name + "_dy");
      follow0_.assign(1 + setup_.rod_probes.size(), std::nullopt);
      probes_.emplace(dir + "/probes.csv", setup_.probes, columns);
      record_probes(pressures);
    }
  }
  if (probes_) probes_->flush();
  // The index is the prefix's numeric suffix (the coordinator's output count), so a resumed run
  // continues the series where the checkpoint left it.
  int index = -1;
  if (const auto us = request.path.rfind('_'); us != std::string::npos) {
    try {
      index = std::stoi(request.path.substr(us + 1));
    } catch (const std::exception&) {
      index = -1;
    }
  }
  std::vector<std::vector<double>> rods(rods_.size());  // every rod's polyline, in rod order
  for (std::size_t k = 0; k < rods_.size(); ++k)
    for (const thinfsi::ghost::Vec2& p : rods_[k].rod().points)
      rods[k].push_back(p.x), rods[k].push_back(p.y);
  // The extra fields are made as they are written, one whole-grid field at a time.
  std::vector<thinfsi::fluid_app::SnapshotSeries::Extra> extra{
      {"phi", {}, [&] { return level_set_field(solver_.grid(), rods_); }}};
  if (walls_)
    extra.push_back({"solid", {}, [&] {
                       const thinfsi::fluid::Grid& g = solver_.grid();
                       std::vector<double> solid(std::size_t(g.nx) * std::size_t(g.ny), 0.0);
                       for (const auto& [i, j] : walls_->cells().solid_list())
                         solid[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] = 1.0;
                       return solid;
                     }});
  if (shared())
    snapshots_->write_rods(solver_.grid(), solver_.gas(), solver_.time(), solver_.steps(), gather,
                           extra, index, rods);
  else
    snapshots_->write_rods(solver_, extra, index, rods);
}

template <class Value>
std::vector<double> CoupledFluid::block_values(Value value) const {
  std::vector<double> v;
  v.reserve(std::size_t(solver_.col_end() - solver_.col_begin()) *
            std::size_t(solver_.row_end() - solver_.row_begin()));
  for (int j = solver_.row_begin(); j < solver_.row_end(); ++j)
    for (int i = solver_.col_begin(); i < solver_.col_end(); ++i)
      v.push_back(value(i, j));
  return v;
}

std::string CoupledFluid::rod_dataset(std::size_t k) {
  return k == 0 ? "rod" : "rod_" + std::to_string(k);
}

// The checkpoint holds the flow and the rods the ghost fluid method last saw: the next
// set_interface() then moves each rod from there exactly as in a run that never stopped. A fluid
// with several rods adds "rods" (their count) and rod_<k>/... for rods 1, 2, ...
void CoupledFluid::checkpoint(const std::string& path) {
  const thinfsi::fluid::Field4& U = solver_.state();
  auto block_variable = [&](int k) {
    return block_values([&](int i, int j) { return U[k][U.ext.idx(i, j)]; });
  };
  if (shared() && team_->rank() != 0) {  // rank 0 gathers each variable as it writes it
    for (int k = 0; k < 4; ++k)
      team_->gather_field(block_variable(k));
    return;
  }
  int gathered = 0;
  try {
    write_checkpoint_file(path, [&](int k) {
      ++gathered;
      return team_->gather_field(block_variable(k));
    });
  } catch (...) {
    while (shared() && gathered < 4)
      team_->gather_field(block_variable(gathered++));
    throw;
  }
}

void CoupledFluid::write_checkpoint_file(const std::string& path,
                                         const std::function<std::vector<double>(int)>& gather) {
  std::vector<std::pair<std::string, std::vector<double>>> extra;
  const std::size_t n = std::max<std::size_t>(1, rods_.size());
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> points, velocities;
    double thickness = 0;
    if (k < rods_.size()) {
      const thinfsi::ghost::Rod& r = rods_[k].rod();
      for (const thinfsi::ghost::Vec2& p : r.points)
        points.push_back(p.x), points.push_back(p.y);
      for (const thinfsi::ghost::Vec2& v : r.velocity)
        velocities.push_back(v.x), velocities.push_back(v.y);
      thickness = r.thickness;
    }
    const std::string d = rod_dataset(k);
    extra.push_back({d + "/points", points});
    extra.push_back({d + "/velocities", velocities});
    extra.push_back({d + "/thickness", {thickness}});
  }
  if (rods_.size() > 1) extra.push_back({"rods", {double(rods_.size())}});
  if (shared())
    thinfsi::fluid_app::write_checkpoint(solver_.grid(), solver_.gas(), solver_.time(),
                                         solver_.steps(), gather, path, extra);
  else
    thinfsi::fluid_app::write_checkpoint(solver_, path, extra);
}

// A checkpoint that cannot be used leaves the fluid as it was (read_checkpoint checks the file,
// its sizes and its checksum before it changes the flow; the rods are checked here, after).
coupling::StepInfo CoupledFluid::restore(const std::string& path) {
  const thinfsi::fluid::Field4 flow = solver_.state();
  const double time = solver_.time();
  const long steps = solver_.steps();
  try {
    // Rank 0 reads the file (it may be on rank 0's host only) and sends every process the same.
    std::vector<std::vector<double>> rod;  // points, velocities, thickness of rods 0, 1, ...
    std::string error;
    thinfsi::fluid_app::WholeState whole;  // on rank 0 of several, until it is scattered
    if (!shared() || team_->rank() == 0) try {
        const std::vector<double> count = thinfsi::fluid_app::checkpoint_extra(path, "rods");
        const std::size_t n = count.empty() ? 1 : std::size_t(count[0]);
        std::vector<std::string> names;
        for (std::size_t k = 0; k < n; ++k)
          for (const char* part : {"/points", "/velocities", "/thickness"})
            names.push_back(rod_dataset(k) + part);
        if (n > 1) names.push_back("rods");
        rod = shared() ? thinfsi::fluid_app::read_checkpoint(solver_.grid(), solver_.gas(), path,
                                                             names, whole)
                       : thinfsi::fluid_app::read_checkpoint(solver_, path, names);
        rod.resize(3 * n);
      } catch (const std::exception& e) {
        error = e.what();
      }
    if (shared()) {
      error = team_->broadcast(error);
      if (error.empty()) {
        team_->scatter_state(whole.U, solver_.state());
        std::vector<double> clock{whole.time, double(whole.steps), double(rod.size())};
        whole = {};
        team_->broadcast(clock);
        solver_.set_time(clock[0], long(clock[1]));
        rod.resize(std::size_t(clock[2]));
        for (std::vector<double>& v : rod)
          team_->broadcast(v);
      }
    }
    if (!error.empty()) throw std::runtime_error(error);
    std::vector<thinfsi::ghost::Rod> restored;
    for (std::size_t k = 0; 3 * k + 2 < rod.size(); ++k) {
      const std::vector<double>& points = rod[3 * k];
      if (points.empty()) break;
      const std::vector<double>& thickness = rod[3 * k + 2];
      if (thickness.size() != 1)
        throw std::runtime_error(path + ": extra/" + rod_dataset(k) + "/thickness holds " +
                                 std::to_string(thickness.size()) + " numbers, not 1");
      restored.push_back(to_rod({points, rod[3 * k + 1], thickness[0]}));
    }
    if (!restored.empty()) {
      rods_.clear();
      for (std::size_t k = 0; k < restored.size(); ++k)
        rods_.set_rod(k, restored[k], solver_.state());
      attach_hooks();
      if (shared()) team_->set_bands(bands());
      share_bands();  // the band cells beyond this block's halo, of the restored flow
    }
  } catch (const std::exception& e) {
    solver_.state() = flow;
    solver_.set_time(time, steps);
    throw coupling::ModelError(coupling::ErrorCode::invalid_argument, e.what());
  }
  return {solver_.time(), solver_.steps(), 0.0, stable_dt()};
}

}  // namespace thinfsi::fluid_service
