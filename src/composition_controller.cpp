#include "rovsmc/composition_controller.hpp"

#include <algorithm>
#include <cmath>

#include "rovsmc/time_grid.hpp"

namespace rovsmc {

namespace {

KalmanParameters at_period(KalmanParameters p, double period) {
  p.period = period;
  return p;
}

ArduSubPidParameters scaled_pid(const ControllerParameters& c, const Thrusters& thrusters) {
  ArduSubPidParameters p = c.pid;
  set_ardusub_output_scale(thrusters, p);
  return p;
}

}  // namespace

CompositionController::CompositionController(const OutputFeedbackLaw& controller,
                                             const VehicleModel& nominal_model, double step_lo,
                                             double step_hi)
    : controller_(controller),
      levant_(controller.parameters().levant),
      kalman_lo_(nominal_model, at_period(controller.parameters().kalman, step_lo)),
      kalman_hi_(nominal_model, at_period(controller.parameters().kalman, step_hi)),
      step_mid_(0.5 * (step_lo + step_hi)),
      pid_(scaled_pid(controller.parameters(), controller.thrusters())) {}

void CompositionController::reset(const Vec4& eta_hat, const Vec4& nu_hat) noexcept {
  const CosSin j = heading_cos_sin(eta_hat[3]);
  levant_state_ = LevantDifferentiator::initial_state(eta_hat, rotate(j.cos, j.sin, nu_hat));
  kalman_state_ = kalman_lo_.initial_state(eta_hat, nu_hat);
  pid_state_ = ardusub_pid_reset();
  out_ = CompositionOutput{};
  out_.eta_hat = eta_hat;
  out_.nu_hat = nu_hat;
}

const CompositionOutput& CompositionController::update(const CompositionInputs& in) noexcept {
  const ControllerParameters& p = controller_.parameters();
  const PositionMeasurement& y = in.measured;
  // The estimate at t_j.
  VelocityFrame frame = VelocityFrame::body;
  Vec4 pid_velocity;
  switch (p.estimator) {
    case EstimatorType::sliding_mode:
      out_.eta_hat = in.observer_eta_hat;
      out_.nu_hat = in.observer_nu_hat;
      break;
    case EstimatorType::levant:
      levant_.step(levant_state_, y.eta, in.dt);
      out_.eta_hat = levant_state_.z0;
      // Its velocity is earth-fixed (y'); the body velocity at the measured heading.
      out_.nu_hat = LevantDifferentiator::body_velocity(levant_state_, y.cos_psi, y.sin_psi);
      break;
    case EstimatorType::kalman: {
      const KalmanEstimator& kalman = in.dt < step_mid_ ? kalman_lo_ : kalman_hi_;
      // Over the interval that ends now the thrusters were asked for the previous command.
      kalman.predict(kalman_state_, controller_.thrusters().body_force(out_.command), y.cos_psi,
                     y.sin_psi);
      kalman.update(kalman_state_, y.eta);
      out_.eta_hat = kalman_state_.eta_hat();
      out_.nu_hat = kalman_state_.nu_hat();
      break;
    }
    case EstimatorType::ideal:
      out_.eta_hat = y.eta;
      out_.nu_hat = in.true_nu;
      break;
  }
  pid_velocity = out_.nu_hat;
  if (p.estimator == EstimatorType::levant) {
    pid_velocity = LevantDifferentiator::earth_velocity(levant_state_);
    frame = VelocityFrame::earth;
  }

  // The law's tau.
  Vec4 tau;
  if (external_law(p.law_type)) {
    plugin_update(in);
    return out_;
  }
  if (p.law_type == LawType::pid) {
    ArduSubPidInputs pid_in;
    pid_in.measured_eta = y.eta;
    pid_in.velocity = pid_velocity;
    pid_in.velocity_frame = frame;
    pid_in.reference = in.reference;
    pid_in.acceleration_z = in.acceleration_z;
    tau = ardusub_pid_update(pid_, pid_state_, pid_in, in.dt).tau;
    out_.sliding_variable.setZero();
  } else {
    struct {
      Vec4 tau, sliding_variable, bias_forces, earth_velocity;
    } law;
    controller_.control_law().evaluate(out_.eta_hat, out_.nu_hat, y.cos_psi, y.sin_psi,
                                       in.reference, in.switching_gain, law);
    tau = law.tau;
    out_.sliding_variable = law.sliding_variable;
  }
  out_.tau_replaced = !tau.allFinite();
  if (out_.tau_replaced) tau.setZero();
  out_.tau = tau;
  controller_.allocate(tau, out_);
  return out_;
}

void CompositionController::plugin_update(const CompositionInputs& in) noexcept {
  out_.sliding_variable.setZero();
  out_.tau_replaced = false;
  PluginResult r;
  if (plugin_ != nullptr) {
    ExternalLawInputs law;
    law.t = in.t;
    law.eta = in.measured.eta;
    law.cos_psi = in.measured.cos_psi;
    law.sin_psi = in.measured.sin_psi;
    law.eta_hat = out_.eta_hat;
    law.nu_hat = out_.nu_hat;
    law.reference = in.reference;
    r = plugin_->step(law);
  } else {
    r.ok = false;
    r.fault = PluginFault::update_failed;
  }
  out_.plugin_fault = r.fault;
  apply(r, out_);
}

UpdateClock::UpdateClock(double period, double step) : ratio_(period / step) {
  whole_ = whole_steps(ratio_) ? std::max<std::int64_t>(1, std::llround(ratio_)) : 0;
  lo_ = whole_ > 0 ? whole_ : std::max<std::int64_t>(1, static_cast<std::int64_t>(ratio_));
  hi_ = whole_ > 0 ? whole_ : lo_ + 1;
}

std::int64_t UpdateClock::first_step(std::int64_t j) const noexcept {
  if (whole_ > 0) return j * whole_;
  // ceil(j P / h), j P / h within a relative 1e-12 of an integer counted as that integer.
  const double x = static_cast<double>(j) * ratio_;
  const double r = std::round(x);
  return static_cast<std::int64_t>(std::abs(x - r) <= 1e-12 * x ? r : std::ceil(x));
}

}  // namespace rovsmc
