// The equivalent-output-injection sliding-mode observer, eqs. (16)/(36) (adaptive, ASMO) and
// (62) (fixed gain, SMO), written in the body frame. Only eta is measured; with
// eta_tilde = eta - eta_hat:
//
//   eta_hat_dot = J(psi) nu_hat + gamma1 . sgn(eta_tilde)
//   z_dot       = (gamma1 . sgn(eta_tilde) - z) / T_f      (equivalent injection, low-pass)
//   M0 nu_hat_dot = J^T(psi) (gamma2 . sgn(z)) - C0(nu_hat) nu_hat - D0(nu_hat) nu_hat - g0
//                   + tau_obs
//   gamma2_dot  = p0 (-eps0 gamma2 + |z|)                   (ASMO; SMO keeps gamma2 fixed)
//
// z estimates J nu - J nu_hat, the earth-fixed velocity error. tau_obs is the force the
// observer believes is applied: B f_cmd, the allocated and clamped thruster commands.
#pragma once

#include "rovsmc/adaptive_gain.hpp"
#include "rovsmc/types.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Defaults are Table II's ANTSMC observer (the ASMO, eq. 36), as for ControlLawParameters, so
/// that a default ControllerParameters is antsmc_preset().
struct ObserverParameters {
  Vec4 gamma1 = Vec4::Constant(8.0);  ///< position injection gain [m/s, rad/s]
  /// Velocity injection gain [N, N m]: adapted, p0 = 9, eps0 = 0.05, gamma2_hat(0) = 0.
  GainLaw gamma2 = GainLaw::adapted(Vec4::Constant(9.0), Vec4::Constant(0.05), Vec4::Zero());
  double filter_time_constant = 0.005;  ///< T_f of the equivalent-injection filter [s]
};

/// The observer's evolving quantities.
struct ObserverState {
  Vec4 eta_hat = Vec4::Zero();  ///< estimated earth-fixed position [m, rad]
  Vec4 nu_hat = Vec4::Zero();   ///< estimated body-fixed velocity [m/s, rad/s]
  Vec4 z = Vec4::Zero();        ///< equivalent injection, (gamma1 sgn(eta_tilde))_eq [m/s]
  Vec4 gamma2 = Vec4::Zero();   ///< velocity injection gain in use [N, N m]
};

/// The two terms of the observer's right-hand side that depend on the estimate and the
/// measured heading alone, and that the control law at the same state computes too
/// (ControlOutput): the closed loop hands them over instead of evaluating them twice.
struct ObserverTerms {
  Vec4 bias_forces;     ///< C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0 [N, N m]
  Vec4 earth_velocity;  ///< J(psi) nu_hat, the estimated earth-fixed velocity [m/s, rad/s]
};

/// Evaluates the observer's right-hand side. Immutable; holds the nominal model.
class Observer {
 public:
  Observer(const VehicleModel& nominal_model, const ObserverParameters& parameters);

  const ObserverParameters& parameters() const { return parameters_; }
  const VehicleModel& nominal_model() const { return model_; }

  /// The initial observer state with gamma2 at its law's initial value.
  ObserverState initial_state(const Vec4& eta_hat, const Vec4& nu_hat) const;

  /// Time derivative of the observer state.
  /// @param eta_measured measured earth-fixed position
  /// @param cos_psi, sin_psi cosine and sine of the measured heading
  /// @param tau_obs body-frame force the observer assumes applied (B f_cmd) [N, N m]
  /// (Inline: it runs in every RK4 stage of the simulation and in every evaluation of the
  /// kernel's sub-steps.)
  void derivative(const ObserverState& state, const Vec4& eta_measured, double cos_psi,
                  double sin_psi, const Vec4& tau_obs, ObserverState& rate) const {
    derivative(state, eta_measured, cos_psi, sin_psi, tau_obs, terms(state, cos_psi, sin_psi),
               rate);
  }
  /// The same with terms(state, cos_psi, sin_psi) given (the control law at the same state and
  /// heading has them: ControlOutput::bias_forces and earth_velocity).
  [[gnu::always_inline]] void derivative(const ObserverState& state, const Vec4& eta_measured,
                                         double cos_psi, double sin_psi, const Vec4& tau_obs,
                                         const ObserverTerms& terms, ObserverState& rate) const {
    const double c = cos_psi;
    const double s = sin_psi;
    // Position injection gamma1 sgn(eta - eta_hat), earth-fixed.
    const Vec4 injection = parameters_.gamma1.cwiseProduct(sgn(Vec4(eta_measured - state.eta_hat)));
    rate.eta_hat = terms.earth_velocity + injection;
    // First-order filter: z tracks the low-frequency part of the injection.
    rate.z = (injection - state.z) * inverse_filter_time_constant_;
    // Velocity injection gamma2 sgn(z), rotated into the body frame (J^-1 = J^T).
    const Vec4 velocity_injection =
        rotate_transposed(c, s, state.gamma2.cwiseProduct(sgn(state.z)));
    rate.nu_hat = model_.acceleration_from_bias(terms.bias_forces, velocity_injection + tau_obs);
    rate.gamma2 = parameters_.gamma2.derivative(state.gamma2, state.z);
  }
  /// C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0 and J(psi) nu_hat at `state`.
  ObserverTerms terms(const ObserverState& state, double cos_psi, double sin_psi) const {
    return {model_.bias_forces(state.nu_hat), rotate(cos_psi, sin_psi, state.nu_hat)};
  }

 private:
  VehicleModel model_;
  ObserverParameters parameters_;
  double inverse_filter_time_constant_;
};

}  // namespace rovsmc
