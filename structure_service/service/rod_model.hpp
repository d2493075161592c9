// The rod as a coupling participant: cosim::StructureModel over rod::Rod. No socket and no
// protobuf here; structure_service.cpp puts it behind the protocol.
#pragma once

#include <string>
#include <vector>

#include "coupling/models.hpp"
#include "rod/rod.hpp"
#include "rod_case.hpp"

namespace structure_service {

// The rod of a coupled case (rod_case.hpp, the one place that converts case messages).
using rod_app::rod_params_of;

class CoupledRod final : public thinfsi::cosim::StructureModel {
 public:
  explicit CoupledRod(rod::RodParams params);

  thinfsi::cosim::SolverInfo info() const override;
  thinfsi::cosim::InterfaceGeometry interface() const override;
  thinfsi::cosim::Quadrature quadrature() const override;
  void set_pressures(const thinfsi::cosim::Pressures& pressures) override;
  thinfsi::cosim::StepInfo advance(double dt) override;
  thinfsi::cosim::Energies energies() const override;
  void output(const thinfsi::cosim::Output& request) override;
  void checkpoint(const std::string& path) override;
  thinfsi::cosim::StepInfo restore(const std::string& path) override;

  const rod::Rod& rod() const { return rod_; }

 private:
  rod::Rod rod_;
  std::int64_t steps_ = 0;
  double external_work_ = 0;       // work of the face pressures on the rod, summed over the steps
  Eigen::VectorXd previous_load_;  // the load of the last step (zero before the first)
  thinfsi::cosim::Pressures pressures_;  // the last load
};

}  // namespace structure_service
