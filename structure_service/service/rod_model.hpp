// The rod as a coupling participant: coupling::StructureModel over thinfsi::rod::Rod. No socket and
// no protobuf here; structure_service.cpp puts it behind the protocol.
#pragma once

#include <string>
#include <vector>

#include "coupling/models.hpp"
#include "rod/rod.hpp"
#include "rod_case.hpp"

namespace thinfsi::structure_service {

// The rod of a coupled case (rod_case.hpp, the one place that converts case messages).
using thinfsi::rod_app::rod_params_of;

class CoupledRod final : public thinfsi::coupling::StructureModel {
 public:
  explicit CoupledRod(thinfsi::rod::RodParams params);

  thinfsi::coupling::SolverInfo info() const override;
  thinfsi::coupling::InterfaceGeometry interface() const override;
  thinfsi::coupling::Quadrature quadrature() const override;
  void set_pressures(const thinfsi::coupling::Pressures& pressures) override;
  thinfsi::coupling::StepInfo advance(double dt) override;
  thinfsi::coupling::Energies energies() const override;
  void output(const thinfsi::coupling::Output& request) override;
  void checkpoint(const std::string& path) override;
  thinfsi::coupling::StepInfo restore(const std::string& path) override;

  const thinfsi::rod::Rod& rod() const { return rod_; }

 private:
  thinfsi::rod::Rod rod_;
  std::int64_t steps_ = 0;
  double external_work_ = 0;       // work of the face pressures on the rod, summed over the steps
  Eigen::VectorXd previous_load_;  // the load of the last step (zero before the first)
  thinfsi::coupling::Pressures pressures_;  // the last load
};

}  // namespace thinfsi::structure_service