// The plant alone -- the true vehicle, its thrusters with their lag and limits, and the
// disturbance d(t) -- as a system stepped by a held thruster command: what simulate() integrates
// between the samples of a sampled-data controller, for a loop that runs the controller
// somewhere else (Python's rovsmc.Plant, a hardware-in-the-loop bench, a learning environment).
//
//   eta_dot = J nu,  M nu_dot = B f + J^T d(t) - C(nu) nu - D(nu) nu - g,
//   f_dot = (clamp(f_cmd) - f) / T_thr                         (closed_loop.hpp, thrusters.hpp)
//
// Nothing is computed here: the right-hand side is ClosedLoop::plant_derivative, the step is
// rk4_step on the scenario's time grid (TimeGrid) with the time signals simulate() uses
// (StageTimeSignals), so a Plant driven at the samples by the commands of the scenario's
// sampled kernel reproduces simulate()'s trajectory bit for bit (tests/test_plant.cpp).
#pragma once

#include <cstdint>
#include <optional>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {

/// The plant of a closed loop (ClosedLoopParameters: plant, thrusters, disturbance; the
/// controller's parameters are not used) on the time grid of `step`. Holds its state; not
/// copyable (its time signals refer to its own loop).
class Plant {
 public:
  /// At the state `initial` (eta, nu; thrust zero) at t = 0. `step` [s] > 0 is the RK4 step,
  /// simulation.step for the scenario's plant. For a scenario's plant pass
  /// scenario.loop_for(...): its current's Gauss-Markov knots cover simulation.duration
  /// (CurrentParameters::horizon; scenario.loop has none, the current held after t = 0).
  Plant(const ClosedLoopParameters& loop, const InitialConditions& initial, double step);
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Back to t = 0 at the initial state.
  void reset();
  /// One RK4 step of step() seconds with the thruster command `command` [N] held; entries past
  /// the thruster count are ignored. The command is clamped to each thruster's limits
  /// (Thrusters::clamp, when saturation is on) before it drives the lag, as the allocation
  /// clamps it in the loop; it must be finite (the caller checks: a NaN command makes the
  /// thrust NaN). Real-time safe: no allocation, no exceptions.
  void step(const ThrustVector& command);
  /// `count` steps with the same command.
  void steps(const ThrustVector& command, std::int64_t count) {
    for (std::int64_t i = 0; i < count; ++i) step(command);
  }

  /// The number of steps of step() in `dt` [s], or nothing when dt is not a positive integer
  /// multiple of it (whole_steps, time_grid.hpp: the scenario's rule for its intervals).
  std::optional<std::int64_t> steps_in(double dt) const;

  const ClosedLoop& loop() const { return loop_; }
  const Thrusters& thrusters() const { return loop_.thrusters(); }
  /// The RK4 step h [s].
  double step_size() const { return grid_.step(); }
  /// Steps since the last reset.
  std::int64_t step_count() const { return k_; }
  /// t = grid_time(step_count(), h) [s], simulate()'s time of the same step.
  double time() const { return grid_.time(k_); }
  /// The state: eta [m, rad] (earth-fixed), nu [m/s, rad/s] (body-fixed) and the actual thruster
  /// forces thrust() [N]; the controller's blocks are zero.
  const ClosedLoopState& state() const { return x_; }
  /// The command the last step applied, after clamping [N] (zero after a reset).
  const ThrustVector& command() const { return command_; }

 private:
  ClosedLoop loop_;
  InitialConditions initial_;
  TimeGrid grid_;
  StageTimeSignals signals_;  // refers to loop_
  ClosedLoopState x_;
  ClosedLoopState k1_, k2_, k3_, k4_, scratch_;
  ThrustVector command_ = ThrustVector::Zero();
  std::int64_t k_ = 0;
};

}  // namespace rovsmc
