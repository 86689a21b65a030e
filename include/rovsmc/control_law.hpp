// The output-feedback (adaptive) nonsingular terminal sliding-mode law, eqs. (37)-(41).
// SMC (eq. 64), NTSMC (eq. 63) and ANTSMC are parameter presets of this one law.
//
// With the observer's eta_hat, nu_hat and the measured heading psi:
//   e1 = eta_hat - eta_d,   e2 = J(psi) nu_hat - eta_d_dot,   s = e1 + beta . sig(e2)^alpha
//   tau  = tau1 + tau2 + tau3
//   tau1 = M0 J^T (eta_d_ddot - J_dot nu_hat) + C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0
//   tau2 = -M0 J^T [(k1 . s + k2 . sig(s)^phi + sig(e2)^(2 - alpha)) / (beta . alpha)]
//   tau3 = -M0 J^T [K . switch(s)],  switch = sgn, or sat(s / Delta) with a boundary layer
//   K_dot = p (-eps K + |s|)                                      (ANTSMC; else K fixed)
//
// **Erratum**: eq. (41) prints eta_d_dot - J nu_hat in tau1; the derivation (38)-(47) and
// eqs. (63)-(64) need eta_d_ddot - J_dot nu_hat, with J_dot = r_hat dJ/dpsi.
#pragma once

#include "rovsmc/adaptive_gain.hpp"
#include "rovsmc/signals.hpp"
#include "rovsmc/types.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Gains of the law, per DOF. Defaults are Table II's ANTSMC.
struct ControlLawParameters {
  Vec4 alpha = Vec4::Constant(9.0 / 7.0);  ///< 1 (SMC) or 1 < alpha < 2 (terminal surface)
  Vec4 beta = Vec4::Constant(1.0);         ///< surface weight [s^alpha / m^(alpha-1)], > 0
  Vec4 k1 = Vec4::Constant(1.0);           ///< linear reaching gain, >= 0
  Vec4 k2 = Vec4::Constant(1.0);           ///< power reaching gain, >= 0
  Vec4 phi = Vec4::Constant(3.0 / 7.0);    ///< power reaching exponent, 0 < phi < 1
  /// K, the switching gain [m/s^2, rad/s^2] (it multiplies M0 J^T)
  GainLaw gain = GainLaw::adapted(Vec4::Constant(9.0), Vec4::Constant(0.05), Vec4::Zero());
  Vec4 boundary_layer = Vec4::Zero();  ///< Delta of eq. (65); 0 selects sgn(s)
};

/// The law's output at one instant.
struct ControlOutput {
  Vec4 tau = Vec4::Zero();               ///< commanded body force/moment, before allocation
  Vec4 sliding_variable = Vec4::Zero();  ///< s
};

/// Evaluates the control law. Immutable; holds the nominal model.
class ControlLaw {
 public:
  ControlLaw(const VehicleModel& nominal_model, const ControlLawParameters& parameters);

  const ControlLawParameters& parameters() const { return parameters_; }

  /// @param eta_hat, nu_hat observer estimates
  /// @param cos_psi, sin_psi of the measured heading
  /// @param reference eta_d and its first two derivatives
  /// @param switching_gain K in use (fixed, or the adaptive state)
  void evaluate(const Vec4& eta_hat, const Vec4& nu_hat, double cos_psi, double sin_psi,
                const SignalSample& reference, const Vec4& switching_gain,
                ControlOutput& out) const;

 private:
  VehicleModel model_;
  ControlLawParameters parameters_;
  Vec4 beta_alpha_inverse_;  // 1 / (beta alpha)
  Vec4 two_minus_alpha_;
  Vec4 boundary_layer_inverse_;  // 1 / Delta, unused where Delta = 0
  // Exponents in sevenths (types.hpp: exponent_in_sevenths), 0 where std::pow is used; alpha's
  // is also 0 where alpha = 1 (SMC: sig(e2)^1 = e2 exactly).
  Eigen::Matrix<int, kDof, 1> alpha_sevenths_;
  Eigen::Matrix<int, kDof, 1> phi_sevenths_;
  // The same for all four DOF, or 0: the powers then run on the four lanes at once.
  int uniform_alpha_sevenths_ = 0;
  int uniform_phi_sevenths_ = 0;
  bool linear_surface_ = false;   // alpha = 1 on every DOF (SMC)
  bool power_gain_zero_ = false;  // k2 = 0 on every DOF (NTSMC, SMC)
  bool boundary_layer_ = false;   // Delta > 0 on some DOF
};

}  // namespace rovsmc
