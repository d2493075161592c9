// The fluid as a coupling participant: coupling::FluidModel over thinfsi::fluid::Solver and the
// ghost fluid method. No socket and no protobuf here; fluid_service.cpp puts it behind the
// protocol.
#pragma once

#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "case_setup.hpp"
#include "coupling/models.hpp"
#include "fluid/obstacles.hpp"
#include "fluid/solver.hpp"
#include "fluid/stage_hooks.hpp"
#include "ghost/ghost_fluid.hpp"
#include "ghost/several_rods.hpp"
#include "ghost/stencil_view.hpp"
#include "probes.hpp"
#include "snapshot.hpp"
#include "team.hpp"

namespace thinfsi::fluid_service {

// ADVANCE refused for a non-physical state at RK stage `stage` (the flow is unchanged).
class StepRefused : public thinfsi::coupling::ModelError {
 public:
  StepRefused(const std::string& message, int stage)
      : ModelError(thinfsi::coupling::ErrorCode::model_failure, message), stage_(stage) {}
  int stage() const { return stage_; }

 private:
  int stage_;
};

class CoupledFluid final : public thinfsi::coupling::FluidModel {
 public:
  // With a team of several processes, this one keeps its block of the grid; each call below is then
  // made on every process of the team, in the same order (fluid_service/parallel/ranks.hpp).
  explicit CoupledFluid(const thinfsi::fluid_app::FluidSetup& setup, Team* team = nullptr);

  thinfsi::coupling::SolverInfo info() const override;
  void set_interface(const thinfsi::coupling::InterfaceGeometry& geometry) override;
  double stable_dt() override;
  thinfsi::coupling::Pressures pressures(const thinfsi::coupling::PressureQuery& query) override;
  thinfsi::coupling::StepInfo advance(double dt) override;
  thinfsi::coupling::Pressures set_interface_and_pressures(
      const thinfsi::coupling::InterfaceGeometry& geometry,
      const thinfsi::coupling::PressureQuery& query) override;
  void output(const thinfsi::coupling::Output& request) override;
  void checkpoint(const std::string& path) override;
  thinfsi::coupling::StepInfo restore(const std::string& path) override;
  bool repeats_steps() const override { return true; }
  void save_step() override;
  thinfsi::coupling::StepInfo repeat_step() override;
  // On several processes, where a refused step is undone at the next call on every process
  // (fluid::RowExchange::settles_after_step; fluid_service/parallel/ranks.cpp): back to the flow
  // before the last step, its band cells shared again. Every process calls it, in step.
  void undo_step();

  const thinfsi::fluid::Solver& solver() const { return solver_; }
  // The ghost fluid of the first rod (nullptr before any SET_INTERFACE); rods() has them all.
  const thinfsi::ghost::GhostFluid* ghost() const { return rods_.size() ? &rods_[0] : nullptr; }
  const thinfsi::ghost::GhostFluids& rods() const { return rods_; }

 private:
  void attach_hooks();  // the rods' ghost fluids, then the obstacle walls that see them all
  // Rod `k` of the checkpoint's datasets ("rod/..." for the first, "rod_<k>/..." for the others).
  static std::string rod_dataset(std::size_t k);
  bool shared() const { return team_ && team_->size() > 1; }
  std::vector<SharedBand> bands();  // every rod's, in rod order
  // The snapshot or checkpoint file on rank 0 (or the one process); on several processes
  // gather(q) brings field q of the whole grid.
  // `pressures`: the probes' (probe_pressures()), the first row of probes.csv.
  void write_snapshot(const thinfsi::coupling::Output& request,
                      const thinfsi::fluid_app::SnapshotSeries::FieldSource& gather,
                      const std::vector<double>& pressures);
  void write_checkpoint_file(const std::string& path,
                             const std::function<std::vector<double>(int)>& gather);
  // value(i, j) of each cell of this process's block, row-major.
  template <class Value>
  std::vector<double> block_values(Value value) const;
  void share_bands();  // the bands' cells of the state, from their owners to every process
  thinfsi::coupling::StepInfo shared_step_info(std::exception_ptr failed);
  // pressures() in parts: the queried rod (its checks), this process's samples, rank 0's answer.
  const thinfsi::ghost::GhostFluid& queried_rod(const thinfsi::coupling::PressureQuery& q) const;
  std::vector<double> own_samples(const thinfsi::ghost::GhostFluid& ghost,
                                  const thinfsi::coupling::PressureQuery& q,
                                  std::vector<int>& owners) const;
  static thinfsi::coupling::Pressures pressures_of(const std::vector<double>& pairs);

  thinfsi::fluid_app::FluidSetup setup_;
  thinfsi::fluid::Solver solver_;
  std::optional<thinfsi::fluid::ObstacleWalls> walls_;
  thinfsi::ghost::GhostFluids rods_;  // one ghost fluid per interface (several structures)
  std::unique_ptr<thinfsi::ghost::GhostFluidsStencilView> view_;  // every rod, for the walls
  thinfsi::fluid::StageHooks hooks_;
  std::optional<thinfsi::fluid_app::SnapshotSeries> snapshots_;
  // probes.csv beside the snapshots when the case has probes, from the first output on: the
  // probes' pressures and the rod's tip displacement from where the first output saw it.
  std::optional<thinfsi::fluid_app::ProbeRecorder> probes_;
  // Where the first output saw each followed node: the first rod's tip, then rod_probes.
  std::vector<std::optional<thinfsi::ghost::Vec2>> follow0_;
  bool probing_ = false;  // every process: an output has started the probes (the case has some)
  std::vector<double> probe_pressures();
  void record_probes(const std::vector<double>& pressures);  // rank 0 (or the one process)
  std::optional<thinfsi::ghost::Vec2> rod_node(int rod, int from_tip) const;
  // What save_step() kept: the flow, its time and step, the rod the ghost fluid method had met.
  struct Saved {
    thinfsi::fluid::Field4 flow;
    double time = 0.0;
    long steps = 0;
    std::vector<thinfsi::ghost::Rod> rods;  // every rod where it was, in order
  };
  std::optional<Saved> saved_;
  Team* team_ = nullptr;
};

// The level set of the current bands for output: phi in band cells, +band radius elsewhere.
std::vector<double> level_set_field(const thinfsi::fluid::Grid& grid,
                                    const thinfsi::ghost::GhostFluids& rods);

}  // namespace thinfsi::fluid_service