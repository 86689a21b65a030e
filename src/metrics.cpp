#include "rovsmc/metrics.hpp"

#include <limits>

namespace rovsmc {

MetricsAccumulator::MetricsAccumulator(const Thrusters& thrusters, double settling_time,
                                       double convergence_band, double observer_band)
    : thrusters_(&thrusters),
      settling_time_(settling_time),
      band_(convergence_band),
      observer_band_(observer_band) {}

void MetricsAccumulator::add(double t, const ClosedLoopState& x, const ClosedLoopOutputs& out,
                             double step) {
  const Vec4 error = x.eta() - out.reference;
  const Vec4 estimate_error = x.eta() - x.eta_hat();
  for (int i = 0; i < kDof; ++i) {
    if (std::abs(error[i]) >= band_) {
      outside_[i] = true;
    } else if (outside_[i] || samples_ == 0) {
      outside_[i] = false;
      entered_[i] = t;
    }
    if (std::abs(estimate_error[i]) >= observer_band_) {
      observer_outside_[i] = true;
    } else if (observer_outside_[i] || samples_ == 0) {
      observer_outside_[i] = false;
      observer_entered_[i] = t;
    }
  }

  const Vec5 thrust = x.thrust();
  if (t >= settling_time_) {
    tracking_sq_ += error.cwiseAbs2();
    tracking_max_ = tracking_max_.cwiseMax(error.cwiseAbs());
    velocity_sq_ += (x.nu() - x.nu_hat()).cwiseAbs2();
    if (settled_samples_ > 0) {
      tau_tv_ += (out.tau - previous_tau_).cwiseAbs();
      thrust_tv_ += (thrust - previous_thrust_).cwiseAbs();
      command_tv_ += (out.command - previous_command_).cwiseAbs();
    }
    ++settled_samples_;
  }
  previous_tau_ = out.tau;
  previous_thrust_ = thrust;
  previous_command_ = out.command;

  energy_ += thrust.squaredNorm() * step;
  if (thrusters_->at_limit(out.command)) ++saturated_samples_;
  ++samples_;
  last_time_ = t;
}

Metrics MetricsAccumulator::finish(const ClosedLoopState& final_state, double end_time) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Metrics m;
  const double settled = static_cast<double>(settled_samples_);
  if (settled_samples_ > 0) {
    m.tracking_rms = (tracking_sq_ / settled).cwiseSqrt();
    m.velocity_estimate_rms = (velocity_sq_ / settled).cwiseSqrt();
    m.tracking_max = tracking_max_;
  } else {
    m.tracking_rms.setConstant(kNaN);
    m.velocity_estimate_rms.setConstant(kNaN);
    m.tracking_max.setConstant(kNaN);
  }
  const double settled_span = end_time - settling_time_;
  if (settled_samples_ > 1 && settled_span > 0.0) {
    m.tau_total_variation = tau_tv_ / settled_span;
    m.thrust_total_variation = thrust_tv_ / settled_span;
    m.command_total_variation = command_tv_ / settled_span;
  } else {
    m.tau_total_variation.setConstant(kNaN);
    m.thrust_total_variation.setConstant(kNaN);
    m.command_total_variation.setConstant(kNaN);
  }
  for (int i = 0; i < kDof; ++i) {
    m.convergence_time[i] = outside_[i] ? kNaN : entered_[i];
    m.observer_convergence_time[i] = observer_outside_[i] ? kNaN : observer_entered_[i];
  }
  m.control_energy = energy_;
  m.saturation_fraction =
      samples_ > 0 ? static_cast<double>(saturated_samples_) / static_cast<double>(samples_) : 0.0;
  m.final_gain = final_state.switching_gain();
  m.final_gamma2 = final_state.gamma2();
  m.duration = end_time;
  return m;
}

}  // namespace rovsmc
