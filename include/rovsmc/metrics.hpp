// Performance measures of one run, accumulated on every integration step (so they do not
// depend on the log interval). "After settling" means samples with t >= settling_time.
#pragma once

#include <cstdint>

#include "rovsmc/closed_loop.hpp"

namespace rovsmc {

struct Metrics {
  // Tracking, e = eta - eta_d (true position against the reference) [m, rad].
  Vec4 tracking_rms = Vec4::Zero();  ///< RMS of e after settling
  Vec4 tracking_max = Vec4::Zero();  ///< max |e| after settling
  /// Time after which |e| stays below the convergence band [s]; NaN if it never does.
  Vec4 convergence_time = Vec4::Zero();
  // Observer.
  /// Time after which |eta - eta_hat| stays below the observer band [s]; NaN if never.
  Vec4 observer_convergence_time = Vec4::Zero();
  Vec4 velocity_estimate_rms = Vec4::Zero();  ///< RMS of nu - nu_hat after settling [m/s, rad/s]
  // Control effort. Total variation per second, sum |x_k - x_(k-1)| / (T - settling_time), of
  // consecutive integration steps after settling: the chattering index.
  Vec4 tau_total_variation = Vec4::Zero();      ///< of tau [N/s, N m/s]
  Vec5 thrust_total_variation = Vec5::Zero();   ///< of the actual thrusts u1..u5 [N/s]
  Vec5 command_total_variation = Vec5::Zero();  ///< of the commands f_cmd [N/s]
  double control_energy = 0.0;                  ///< integral of sum u_i^2 over the run [N^2 s]
  double saturation_fraction = 0.0;             ///< fraction of steps with any command at a limit
  // Adaptive gains at the end of the run (constant for fixed gains).
  Vec4 final_gain = Vec4::Zero();    ///< K
  Vec4 final_gamma2 = Vec4::Zero();  ///< gamma2
  double duration = 0.0;             ///< simulated time covered [s]
};

/// Streams samples into Metrics. Real-time safe.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const Thrusters& thrusters, double settling_time, double convergence_band,
                     double observer_band);

  /// One sample per integration step, at t, with the outputs evaluated at that state.
  void add(double t, const ClosedLoopState& x, const ClosedLoopOutputs& outputs, double step);
  /// The metrics over every sample added; `end_time` is the last sample's time.
  Metrics finish(const ClosedLoopState& final_state, double end_time) const;

 private:
  const Thrusters* thrusters_;
  double settling_time_;
  double band_;
  double observer_band_;
  // Accumulators.
  std::int64_t samples_ = 0;
  std::int64_t settled_samples_ = 0;
  std::int64_t saturated_samples_ = 0;
  double last_time_ = 0.0;
  Vec4 tracking_sq_ = Vec4::Zero();
  Vec4 tracking_max_ = Vec4::Zero();
  Vec4 velocity_sq_ = Vec4::Zero();
  // Convergence: time of the first sample inside the band after the last one outside it, and
  // whether the latest sample is outside (then not converged, so far).
  Vec4 entered_ = Vec4::Zero();
  Vec4 observer_entered_ = Vec4::Zero();
  bool outside_[kDof] = {false, false, false, false};
  bool observer_outside_[kDof] = {false, false, false, false};
  Vec4 tau_tv_ = Vec4::Zero();
  Vec5 thrust_tv_ = Vec5::Zero();
  Vec5 command_tv_ = Vec5::Zero();
  Vec4 previous_tau_ = Vec4::Zero();
  Vec5 previous_thrust_ = Vec5::Zero();
  Vec5 previous_command_ = Vec5::Zero();
  double energy_ = 0.0;
};

}  // namespace rovsmc
