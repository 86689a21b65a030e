// A composition other than the paper's (composition.hpp) as one discrete-time controller:
// at each update, the estimator's step on the measured position, the law's tau from the
// estimate and the reference, and the allocation's f_cmd (held until the next update).
//
//   update j, at t_j, dt = t_j - t_(j-1):
//     estimate:  levant  z <- z + dt (Levant 2003, eq. (4): z0' = z1 - l1 L^(1/2) |z0 - y|^(1/2)
//                        sgn(z0 - y), z1' = -l0 L sgn(z0 - y))            (Euler, at dt)
//                kalman  predict over dt with the applied tau_(j-1) = B f_cmd(j-1), update on y
//                sliding_mode  the paper's observer, integrated with the plant (the caller's
//                        eta_hat, nu_hat at t_j)
//                ideal   eta_hat = y, nu_hat = the true nu (the upper bound)
//     law:       tsm  tau, s = eqs. (37)-(41) at (eta_hat, nu_hat, psi_m, eta_d, K), K the
//                     caller's (integrated with the plant: eq. (40) with the held s)
//                pid  ArduSub's cascade (ardusub_pid.hpp) on y and nu_hat, with dt
//                plugin  the user's library (plugin_controller.hpp) on t, y, the estimate and
//                     the reference: its tau, or its thrust commands (clamped to the limits,
//                     not allocated); law.update continuous: not here, but evaluate_plugin()
//                     in every RK4 stage (simulation_loop.hpp, CompositionPolicy)
//     allocation: f_cmd = allocation(tau), OutputFeedbackLaw::allocate (the paper's or WLS)
//
// The update allocates nothing, throws nothing and does no I/O. A non-finite tau (an estimator
// that diverged) is replaced by zero for the thrusters, so that the command is finite and within
// the limits whatever came in; the estimate keeps its non-finite value, and the caller's state
// check reports the run's numerical fault.
#pragma once

#include <cstdint>

#include "rovsmc/ardusub_pid.hpp"
#include "rovsmc/kalman_estimator.hpp"
#include "rovsmc/levant_differentiator.hpp"
#include "rovsmc/output_feedback.hpp"
#include "rovsmc/plugin_controller.hpp"

namespace rovsmc {

/// What one update reads.
struct CompositionInputs {
  double t = 0.0;                ///< the update's time [s] (a plugin's input)
  double dt = 0.0;               ///< since the previous update (the first: the period) [s]
  PositionMeasurement measured;  ///< y and its heading
  SignalSample reference{Vec4::Zero(), Vec4::Zero(), Vec4::Zero()};
  Vec4 true_nu = Vec4::Zero();           ///< the plant's nu (the ideal estimator only)
  Vec4 observer_eta_hat = Vec4::Zero();  ///< sliding_mode: the observer's eta_hat at t_j
  Vec4 observer_nu_hat = Vec4::Zero();   ///< sliding_mode: its nu_hat
  Vec4 switching_gain = Vec4::Zero();    ///< tsm: K at t_j
  double acceleration_z = 0.0;           ///< pid: the measured earth-z acceleration, down positive
};

/// What one update gives (held until the next).
struct CompositionOutput {
  Vec4 tau = Vec4::Zero();                      ///< [N, N m], finite
  ThrustVector command = ThrustVector::Zero();  ///< f_cmd = allocation(tau) [N]
  Vec4 sliding_variable = Vec4::Zero();         ///< tsm: s; pid: zero
  Vec4 eta_hat = Vec4::Zero();                  ///< the estimator's position [m, rad]
  Vec4 nu_hat = Vec4::Zero();                   ///< its body velocity [m/s, rad/s]
  int allocation_iterations = 0;
  bool allocation_converged = true;
  bool tau_replaced = false;  ///< the law's tau was not finite: zero was allocated
  /// A plugin law's fault (plugin_controller.hpp): tau and the commands are zero, and the run
  /// is to stop with its numerical fault. none for the other laws.
  PluginFault plugin_fault = PluginFault::none;
};

/// The controller of one composition. Holds a reference to `controller` (the loop's
/// OutputFeedbackLaw: its parameters, nominal law and allocation), which must outlive it.
class CompositionController {
 public:
  /// `step_lo` and `step_hi`: the two update intervals the caller's clock gives (equal when its
  /// period is a whole number of plant steps); the Kalman filter is discretized for each.
  CompositionController(const OutputFeedbackLaw& controller, const VehicleModel& nominal_model,
                        double step_lo, double step_hi);

  const ControllerParameters& parameters() const { return controller_.parameters(); }
  const ArduSubPidParameters& pid() const { return pid_; }

  /// The estimators at eta_hat(0), nu_hat(0) (body), the law's memory cleared.
  void reset(const Vec4& eta_hat, const Vec4& nu_hat) noexcept;

  /// The loaded library of a plugin law (law.type plugin), which must outlive this; without
  /// one, a plugin law's update is the fault update_failed.
  void set_plugin(ExternalLaw* plugin) noexcept { plugin_ = plugin; }

  /// One update (see the top of this file).
  const CompositionOutput& update(const CompositionInputs& in) noexcept;

  /// A continuous plugin law (law.update continuous) at one instant, its state unchanged: its
  /// tau allocated, or its commands clamped, into `out` (tau, command, allocation_*; a
  /// ClosedLoopOutputs or CompositionOutput); on a fault zero and the fault returned.
  template <class Output>
  PluginFault evaluate_plugin(const ExternalLawInputs& in, Output& out) const noexcept {
    PluginResult r;
    if (plugin_ != nullptr) {
      r = plugin_->evaluate(in);
    } else {
      r.ok = false;
      r.fault = PluginFault::evaluate_failed;
    }
    apply(r, out);
    return r.fault;
  }

 private:
  // A plugin law: its tau, or its thrust commands (clamped to the limits), or a fault.
  void plugin_update(const CompositionInputs& in) noexcept;
  // A plugin's result into `out`: tau allocated, commands clamped, or zero on a fault.
  template <class Output>
  void apply(const PluginResult& r, Output& out) const noexcept {
    out.allocation_iterations = 0;
    out.allocation_converged = true;
    if (!r.ok) {
      out.tau.setZero();
      out.command.setZero();
    } else if (r.thrust_count > 0) {
      out.command = controller_.thrusters().clamp(r.thrust);  // its commands, within the limits
      out.tau = controller_.thrusters().body_force(out.command);
    } else {
      out.tau = r.tau;
      controller_.allocate(r.tau, out);
    }
  }

  const OutputFeedbackLaw& controller_;
  ExternalLaw* plugin_ = nullptr;
  LevantDifferentiator levant_;
  KalmanEstimator kalman_lo_;
  KalmanEstimator kalman_hi_;
  double step_mid_;  // an interval below it is step_lo's
  ArduSubPidParameters pid_;
  LevantState levant_state_;
  KalmanState kalman_state_;
  ArduSubPidState pid_state_;
  CompositionOutput out_;
};

/// The update instants of a controller of period P on a plant grid of step h: update j at the
/// first step k with k h >= j P (so at ArduSub's 400 Hz on a 0.2-ms grid, intervals of 12 and
/// 13 steps, 400 Hz on average, as ArduPilot's scheduler runs a loop late and its controllers
/// take the measured dt). Steps counted exactly in integers when P is a whole number of them.
class UpdateClock {
 public:
  UpdateClock(double period, double step);
  /// Whether step k is an update step; advances past it.
  bool due(std::int64_t k) noexcept {
    if (k < next_) return false;
    ++count_;
    next_ = first_step(count_);
    return true;
  }
  /// The step of update j.
  std::int64_t first_step(std::int64_t j) const noexcept;
  std::int64_t steps_lo() const { return lo_; }  ///< the shorter interval [steps]
  std::int64_t steps_hi() const { return hi_; }  ///< the longer one (= lo when whole)

 private:
  double ratio_;        // P / h
  std::int64_t whole_;  // P / h when whole, else 0
  std::int64_t lo_, hi_;
  std::int64_t count_ = 0;
  std::int64_t next_ = 0;
};

}  // namespace rovsmc
