// One fluid service on several MPI ranks: rank 0 serves the coupling protocol through a
// LeaderFluid, which makes each state-changing call on every rank (the call and its arguments
// go out by broadcast); the other ranks follow() until rank 0 stops. Info rank 0 answers alone;
// the pressures every rank samples where its block holds the points, gathered on rank 0.
//
// An error on any rank reaches the coordinator: after each call the ranks agree on the first
// rank that failed, and rank 0 reports that rank's error ("fluid rank R of N: ..."). The two
// calls of a coupled step, ADVANCE and SET_INTERFACE with its pressure query, end in a gather to
// rank 0 that brings each rank's outcome with it, and need no agreement (Team::row_sums).
#pragma once

#include <mpi.h>

#include "fluid_model.hpp"

namespace thinfsi::fluid_parallel {

class CallMessage;

class LeaderFluid final : public thinfsi::coupling::FluidModel {
 public:
  LeaderFluid(thinfsi::fluid_service::CoupledFluid& local, MPI_Comm comm);
  ~LeaderFluid() override;  // tells the followers to stop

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
  // Implicit coupling: every rank keeps its block's state and goes back to it.
  bool repeats_steps() const override { return local_.repeats_steps(); }
  void save_step() override;
  thinfsi::coupling::StepInfo repeat_step() override;

 private:
  void send(CallMessage& m);  // the call to every rank (and the undo that waits, first)
  thinfsi::fluid_service::CoupledFluid& local_;
  MPI_Comm comm_;
  // The last ADVANCE was refused: every rank undoes that step before the next call (the blocks
  // do not vote after the step's stages, fluid::RowExchange::settles_after_step).
  bool undo_first_ = false;
};

// The loop of ranks 1..N-1: each call rank 0 broadcasts, made on `local`, until rank 0 stops.
void follow(thinfsi::fluid_service::CoupledFluid& local, MPI_Comm comm);

}  // namespace thinfsi::fluid_parallel
