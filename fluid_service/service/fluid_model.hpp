// The fluid as a coupling participant: cosim::FluidModel over fluid::Solver and the ghost fluid
// method. No socket and no protobuf here; fluid_service.cpp puts it behind the protocol.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "case_setup.hpp"
#include "coupling/models.hpp"
#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "snapshot.hpp"

namespace fluid_service {

class CoupledFluid final : public thinfsi::cosim::FluidModel {
 public:
  explicit CoupledFluid(const fluid_app::FluidSetup& setup);

  thinfsi::cosim::SolverInfo info() const override;
  void set_interface(const thinfsi::cosim::InterfaceGeometry& geometry) override;
  double stable_dt() override;
  thinfsi::cosim::Pressures pressures(const thinfsi::cosim::PressureQuery& query) override;
  thinfsi::cosim::StepInfo advance(double dt) override;
  void output(const thinfsi::cosim::Output& request) override;
  void checkpoint(const std::string& path) override;
  thinfsi::cosim::StepInfo restore(const std::string& path) override;

  const fluid::Solver& solver() const { return solver_; }
  const ghost::GhostFluid* ghost() const { return ghost_.get(); }

 private:
  fluid_app::FluidSetup setup_;
  fluid::Solver solver_;
  std::unique_ptr<ghost::GhostFluid> ghost_;
  std::optional<fluid_app::SnapshotSeries> snapshots_;
};

// The level set of the current band for output: phi in band cells, +band radius elsewhere.
std::vector<double> level_set_field(const fluid::Grid& grid, const ghost::GhostFluid* ghost);

}  // namespace fluid_service
