#include "rod_model.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "common/h5.hpp"

namespace structure_service {
namespace cosim = thinfsi::cosim;

CoupledRod::CoupledRod(rod::RodParams params) : rod_(std::move(params)) {}

cosim::SolverInfo CoupledRod::info() const {
  cosim::SolverInfo i;
  i.role = cosim::Role::structure;
  i.name = "thinfsi-rod";
  i.version = "0.1.0";
  i.capabilities = {"newmark", "output", "checkpoint"};
  i.structure = cosim::StructureInfo{rod_.num_nodes(), rod_.params().section.thickness};
  return i;
}

cosim::InterfaceGeometry CoupledRod::interface() const {
  const rod::InterfaceGeometry g = rod_.interface();
  cosim::InterfaceGeometry out;
  for (const rod::Vec2& p : g.points)
    out.points.push_back(p.x), out.points.push_back(p.y);
  for (const rod::Vec2& v : g.velocities)
    out.velocities.push_back(v.x), out.velocities.push_back(v.y);
  out.thickness = g.thickness;
  return out;
}

cosim::Quadrature CoupledRod::quadrature() const {
  cosim::Quadrature q;
  for (const rod::QuadraturePoint& p : rod_.quadrature_points()) {
    q.points.push_back(p.x.x), q.points.push_back(p.x.y);
    q.normals.push_back(p.n.x), q.normals.push_back(p.n.y);
    q.weights.push_back(p.weight);
  }
  return q;
}

void CoupledRod::set_pressures(const cosim::Pressures& p) {
  if (p.p_plus.size() != std::size_t(rod_.num_quadrature_points()) ||
      p.p_minus.size() != p.p_plus.size())
    throw cosim::ModelError(cosim::ErrorCode::invalid_argument,
                            "pressures: the rod has " +
                                std::to_string(rod_.num_quadrature_points()) +
                                " quadrature points, got " + std::to_string(p.p_plus.size()) +
                                " p_plus and " + std::to_string(p.p_minus.size()) + " p_minus");
  rod_.set_face_pressures(p.p_plus, p.p_minus);
}

cosim::StepInfo CoupledRod::advance(double dt) {
  // Work of the load over the step, trapezoidal in the velocities: F . (x_n+1 - x_n).
  const std::vector<double> x0(rod_.positions().begin(), rod_.positions().end());
  const Eigen::VectorXd f = rod_.external_force();
  try {
    rod_.advance(dt);
  } catch (const std::exception& e) {
    throw cosim::ModelError(cosim::ErrorCode::model_failure, e.what());
  }
  const auto x1 = rod_.positions();
  for (std::size_t k = 0; k < x0.size(); ++k)
    external_work_ += f[Eigen::Index(k)] * (x1[k] - x0[k]);
  ++steps_;
  cosim::StepInfo info{rod_.time(), steps_};
  info.iterations = rod_.last_report().iterations;
  return info;
}

cosim::Energies CoupledRod::energies() const {
  return {rod_.kinetic_energy(), rod_.membrane_energy() + rod_.bending_energy(), external_work_};
}

void CoupledRod::output(const cosim::Output& request) {
  // One CSV row per node: x, y, theta, vx, vy, omega (docs/output.md).
  const std::string path = request.path + ".structure.csv";
  std::ofstream out(path + ".partial");
  out << std::setprecision(17) << "# t = " << request.time << ", step " << request.step
      << "\nx,y,theta,vx,vy,omega\n";
  const auto x = rod_.positions(), v = rod_.velocities();
  for (int a = 0; a < rod_.num_nodes(); ++a) {
    const std::size_t k = 3 * std::size_t(a);
    out << x[k] << ',' << x[k + 1] << ',' << x[k + 2] << ',' << v[k] << ',' << v[k + 1] << ','
        << v[k + 2] << '\n';
  }
  out.close();
  std::filesystem::rename(path + ".partial", path);
}

void CoupledRod::checkpoint(const std::string& path) {
  common::H5Writer h5(path);
  const std::vector<double> s = rod_.save_state();
  h5.write("rod/state", s, {s.size()});
  h5.write_int("rod/step", {steps_}, {1});
  h5.write("rod/external_work", {external_work_}, {1});
  h5.commit();
}

cosim::StepInfo CoupledRod::restore(const std::string& path) {
  try {
    const common::H5Reader h5(path);
    rod_.restore_state(h5.read("rod/state"));
    steps_ = h5.read_int("rod/step").at(0);
    external_work_ = h5.read("rod/external_work").at(0);
  } catch (const std::exception& e) {
    throw cosim::ModelError(cosim::ErrorCode::invalid_argument, e.what());
  }
  return {rod_.time(), steps_, 0.0};
}

}  // namespace structure_service
