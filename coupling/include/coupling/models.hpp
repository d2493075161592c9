// The model interfaces: what a solver implements to take part in a coupled run. They see no
// socket and no protobuf; serve() (serve.hpp) puts one behind a ServerSocket.
//
// A model may throw ModelError(code, message) to refuse a request with a given error code, or any
// std::exception for a failure (reported as MODEL_FAILURE). Either way the service keeps serving.
#pragma once

#include <exception>
#include <string>

#include "coupling/errors.hpp"
#include "coupling/messages.hpp"

namespace thinfsi::coupling {

// The fluid (the Euler solver with the ghost fluid). Calls of one coupled step, in order:
// set_interface, pressures, stable_dt, advance (docs/protocol.md, "A coupled step").
class FluidModel {
 public:
  virtual ~FluidModel() = default;

  // Name, version, capabilities and the grid (info().fluid must be set: dx, dy, nx, ny, x0, y0).
  virtual SolverInfo info() const = 0;

  // The rod at t_n: build the level set phi = distance - h_s/2 in the band, extrapolate the
  // current flow into the ghost cells of both sides and reconstruct the ghost velocities
  // (docs/method.md section 3). Called before every advance.
  virtual void set_interface(const InterfaceGeometry& geometry) = 0;

  // The stable step of the current state, dt_CFL [s].
  virtual double stable_dt() = 0;

  // p_plus at x_q + offset_q n_q and p_minus at x_q - offset_q n_q, each interpolated from the
  // flow as seen from that side; one value per point.
  virtual Pressures pressures(const PressureQuery& query) = 0;

  // One step of size dt (RK2 with the ghost values); returns the new time and step number.
  virtual StepInfo advance(double dt) = 0;

  // SET_INTERFACE with its pressure query (the "pipelined_step" extension, docs/protocol.md
  // section 5): set_interface, then pressures, as one request; an error of the second half says
  // so (PressureRequestError). A model whose every call costs a round of its own (a fluid on
  // several processes) may make the two one.
  virtual Pressures set_interface_and_pressures(const InterfaceGeometry& geometry,
                                                const PressureQuery& query);

  // Writes the fields; `request.path` is a file name prefix.
  virtual void output(const Output& request) {
    (void)request;
    throw ModelError(ErrorCode::not_supported, "this fluid does not write output");
  }
  virtual void checkpoint(const std::string& path) {
    (void)path;
    throw ModelError(ErrorCode::not_supported, "this fluid cannot checkpoint");
  }
  virtual StepInfo restore(const std::string& path) {
    (void)path;
    throw ModelError(ErrorCode::not_supported, "this fluid cannot restore");
  }

  // Repeating a step (the "repeat_step" capability, for implicit coupling): whether the model
  // can; save_step() keeps the current state (the flow and the rod it last met), repeat_step()
  // goes back to it (the kept state stays) and reports its time, step and dt_CFL.
  virtual bool repeats_steps() const { return false; }
  virtual void save_step() {
    throw ModelError(ErrorCode::not_supported, "this fluid cannot repeat a step");
  }
  virtual StepInfo repeat_step() {
    throw ModelError(ErrorCode::not_supported, "this fluid cannot repeat a step");
  }
};

// An error of the pressure half of FluidModel::set_interface_and_pressures: the interface half
// was done. The message starts "its pressure request: ".
class PressureRequestError : public ModelError {
 public:
  using ModelError::ModelError;
};

// f() (a model's pressures), its errors made PressureRequestErrors.
template <class F>
Pressures pressure_request(F&& f) {
  try {
    return f();
  } catch (const PressureRequestError&) {
    throw;
  } catch (const CouplingError& e) {
    throw PressureRequestError(e.code(), "its pressure request: " + e.info().message);
  } catch (const std::exception& e) {
    throw PressureRequestError(ErrorCode::model_failure,
                               std::string("its pressure request: ") + e.what());
  }
}

inline Pressures FluidModel::set_interface_and_pressures(const InterfaceGeometry& geometry,
                                                         const PressureQuery& query) {
  set_interface(geometry);
  return pressure_request([&] { return pressures(query); });
}

// The structure (the rod, a rigid body, ...). Calls of one coupled step, in order:
// (interface, quadrature), set_pressures, advance.
class StructureModel {
 public:
  virtual ~StructureModel() = default;

  // Name, version, capabilities; info().structure (nodes, thickness) should be set.
  virtual SolverInfo info() const = 0;

  // The centerline polyline, its node velocities and the thickness h_s, at the current time.
  virtual InterfaceGeometry interface() const = 0;

  // Where the load is wanted: points on the centerline and unit positive normals (the tangent
  // from node 0 to node N turned by +90 degrees). Weights are optional.
  virtual Quadrature quadrature() const = 0;

  // The structure's own largest stable step (explicit solvers); infinity if none.
  virtual double dt_limit() const { return kInfinity; }

  // The pressure on both faces at each quadrature point, the load for the next step (eq. 21:
  // F_ext = integral (p_minus - p_plus) n N_a ds).
  virtual void set_pressures(const Pressures& pressures) = 0;

  // One step of size dt under the last pressures (Newmark for the rod).
  virtual StepInfo advance(double dt) = 0;

  virtual Energies energies() const { return {}; }

  virtual void output(const Output& request) {
    (void)request;
    throw ModelError(ErrorCode::not_supported, "this structure does not write output");
  }
  virtual void checkpoint(const std::string& path) {
    (void)path;
    throw ModelError(ErrorCode::not_supported, "this structure cannot checkpoint");
  }
  virtual StepInfo restore(const std::string& path) {
    (void)path;
    throw ModelError(ErrorCode::not_supported, "this structure cannot restore");
  }

  // Repeating a step (the "repeat_step" capability, for implicit coupling): whether the model
  // can; save_step() keeps the current state (before the step's load), repeat_step() goes back
  // to it (the kept state stays) and reports its time and step.
  virtual bool repeats_steps() const { return false; }
  virtual void save_step() {
    throw ModelError(ErrorCode::not_supported, "this structure cannot repeat a step");
  }
  virtual StepInfo repeat_step() {
    throw ModelError(ErrorCode::not_supported, "this structure cannot repeat a step");
  }
};

}  // namespace thinfsi::coupling
