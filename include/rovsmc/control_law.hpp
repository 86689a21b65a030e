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

#include <limits>

#include "rovsmc/adaptive_gain.hpp"
#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/fast_power.hpp"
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
  /// C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0, the part of tau1 that the observer's
  /// right-hand side at the same nu_hat needs too (VehicleModel::bias_forces) [N, N m].
  Vec4 bias_forces = Vec4::Zero();
  /// J(psi) nu_hat, the part of e2 that the observer's right-hand side at the same nu_hat and
  /// heading needs too [m/s, rad/s].
  Vec4 earth_velocity = Vec4::Zero();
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
  /// (Inline: it runs in every RK4 stage, and the paper's three presets each take a body
  /// compiled for their exponents; see evaluate_as.)
  /// `out` is a ControlOutput or anything with its four fields (no zeroing to pay for).
  /// `Config` (compiled_configuration.hpp): with Compiled<...>, the body of its form (the
  /// caller has checked it: ClosedLoop::configuration).
  template <class Config = RunTime, class Output = ControlOutput>
  [[gnu::always_inline]] void evaluate(const Vec4& eta_hat, const Vec4& nu_hat, double cos_psi,
                                       double sin_psi, const SignalSample& reference,
                                       const Vec4& switching_gain, Output& out) const {
    switch (Config::kKnown ? Config::kForm : form_) {
      case LawForm::antsmc:
        return evaluate_as<9, 3, Config>(eta_hat, nu_hat, cos_psi, sin_psi, reference,
                                         switching_gain, out);
      case LawForm::ntsmc:
        return evaluate_as<9, kNoPower, Config>(eta_hat, nu_hat, cos_psi, sin_psi, reference,
                                                switching_gain, out);
      case LawForm::smc:
        return evaluate_as<kLinear, kNoPower, Config>(eta_hat, nu_hat, cos_psi, sin_psi, reference,
                                                      switching_gain, out);
      case LawForm::general:
        break;
    }
    evaluate_as<kAny, kAny, Config>(eta_hat, nu_hat, cos_psi, sin_psi, reference, switching_gain,
                                    out);
  }

  /// The body evaluate() runs (set at construction from the exponents and k2).
  LawForm form() const { return form_; }
  /// Whether a boundary layer Delta > 0 is set on some DOF (sat(s / Delta) there).
  bool has_boundary_layer() const { return boundary_layer_; }

 private:
  // The exponents a body of evaluate_as is compiled for: alpha and phi in sevenths on every DOF
  // (Table II: alpha = 9/7, phi = 3/7), alpha = 1 on every DOF (SMC), k2 = 0 on every DOF (no
  // power term: NTSMC, SMC), or kAny, which reads the exponents at run time and covers every
  // law. Each constant body performs the same operations as kAny on its law: the same bits.
  static constexpr int kAny = 0;
  static constexpr int kLinear = 7;
  static constexpr int kNoPower = -1;

  template <int AlphaSevenths, int PhiSevenths, class Config, class Output>
  [[gnu::always_inline]] void evaluate_as(const Vec4& eta_hat, const Vec4& nu_hat, double c,
                                          double s, const SignalSample& reference,
                                          const Vec4& switching_gain, Output& out) const;
  // sig(e2)^alpha and sig(e2)^(2 - alpha) (kAny: alpha read at run time).
  template <int AlphaSevenths>
  [[gnu::always_inline]] void surface_powers(const packet::Real4& e2, packet::Real4& e2_alpha,
                                             packet::Real4& e2_two_minus_alpha) const;
  // k2 sig(s)^phi (kAny: phi and k2 read at run time).
  template <int PhiSevenths>
  [[gnu::always_inline]] packet::Real4 power_term(const packet::Real4& surface) const;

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
  bool linear_surface_ = false;      // alpha = 1 on every DOF (SMC)
  bool power_gain_zero_ = false;     // k2 = 0 on every DOF (NTSMC, SMC)
  bool boundary_layer_ = false;      // Delta > 0 on some DOF
  LawForm form_ = LawForm::general;  // the body of evaluate_as that evaluate() runs
};

template <int AlphaSevenths>
inline void ControlLaw::surface_powers(const packet::Real4& e2, packet::Real4& e2_alpha,
                                       packet::Real4& e2_two_minus_alpha) const {
  // For alpha = n/7 on every DOF (Table II: 9/7) both come from one seventh root of |e2|;
  // alpha = 1 (SMC) is e2 itself; any other exponents take std::pow per DOF.
  if constexpr (AlphaSevenths == kLinear) {
    e2_alpha = e2;
    e2_two_minus_alpha = e2;
  } else if constexpr (AlphaSevenths != kAny) {
    sig_sevenths(e2, AlphaSevenths, 14 - AlphaSevenths, e2_alpha, e2_two_minus_alpha);
  } else if (const int n = uniform_alpha_sevenths_; n > 0) {
    sig_sevenths(e2, n, 14 - n, e2_alpha, e2_two_minus_alpha);
  } else if (linear_surface_) {
    e2_alpha = e2;
    e2_two_minus_alpha = e2;
  } else {
    const ControlLawParameters& p = parameters_;
    for (int i = 0; i < kDof; ++i) {
      if (const int m = alpha_sevenths_[i]; m > 0) {
        const double root = seventh_root(std::abs(e2[i]));
        e2_alpha[i] = sig_sevenths(e2[i], root, m);
        e2_two_minus_alpha[i] = sig_sevenths(e2[i], root, 14 - m);
      } else {
        e2_alpha[i] = sig(e2[i], p.alpha[i]);
        e2_two_minus_alpha[i] = sig(e2[i], two_minus_alpha_[i]);
      }
    }
  }
}

template <int PhiSevenths>
inline packet::Real4 ControlLaw::power_term(const packet::Real4& surface) const {
  using packet::Real4;
  const ControlLawParameters& p = parameters_;
  const Real4 k2 = packet::load(p.k2);
  // With k2 = 0 on every DOF (NTSMC, eq. 63; SMC, eq. 64) it is a signed zero, bit for bit
  // 0 sig(s)^phi wherever s is finite, and the power is not evaluated (a non-finite s gives
  // 0 s = NaN, as 0 sig(s)^phi does).
  if (PhiSevenths == kNoPower || (PhiSevenths == kAny && power_gain_zero_)) {
    const Real4 finite = packet::broadcast(std::numeric_limits<double>::max());
    const Real4 signed_zero = packet::select(surface < packet::broadcast(0.0),
                                             packet::broadcast(-0.0), packet::broadcast(0.0));
    return k2 * packet::select(packet::abs(surface) <= finite, signed_zero, surface);
  }
  if constexpr (PhiSevenths > 0) {
    return k2 * sig_sevenths(surface, PhiSevenths);
  } else {
    if (const int n = uniform_phi_sevenths_; n > 0) return k2 * sig_sevenths(surface, n);
    Real4 power;
    for (int i = 0; i < kDof; ++i) {
      const int m = phi_sevenths_[i];
      power[i] = p.k2[i] * (m > 0 ? sig_sevenths(surface[i], seventh_root(std::abs(surface[i])), m)
                                  : sig(surface[i], p.phi[i]));
    }
    return power;
  }
}

template <int AlphaSevenths, int PhiSevenths, class Config, class Output>
inline void ControlLaw::evaluate_as(const Vec4& eta_hat, const Vec4& nu_hat, double c, double s,
                                    const SignalSample& reference, const Vec4& switching_gain,
                                    Output& out) const {
  using packet::Real4;
  const ControlLawParameters& p = parameters_;
  // Estimated tracking errors, earth-fixed (eq. 37).
  const Real4 e1 = packet::load(eta_hat) - packet::load(reference.value);
  out.earth_velocity = rotate(c, s, nu_hat);
  const Real4 e2 = packet::load(out.earth_velocity) - packet::load(reference.rate);
  Real4 e2_alpha;
  Real4 e2_two_minus_alpha;
  surface_powers<AlphaSevenths>(e2, e2_alpha, e2_two_minus_alpha);
  // s = e1 + beta sig(e2)^alpha (eq. 39).
  const Real4 surface = e1 + packet::load(p.beta) * e2_alpha;
  // k2 sig(s)^phi, the power reaching term of eq. (41).
  const Real4 power = power_term<PhiSevenths>(surface);
  // The switching term: sgn(s), or sat(s / Delta) where a boundary layer is set (eq. 65): a
  // run-time value in every body, behind one predicted branch (cheaper than the select of
  // both: 91 instructions per ANTSMC step), 1 / Delta > 0 on the DOF that have one.
  Real4 switching = packet::sgn(surface);
  if (boundary_layer_) {
    const Real4 inverse = packet::load(boundary_layer_inverse_);
    switching =
        packet::select(inverse > packet::broadcast(0.0), packet::sat(surface * inverse), switching);
  }
  // The reaching terms (k1 s + k2 sig(s)^phi + sig(e2)^(2-alpha)) / (beta alpha) + K switch(s).
  const Real4 reaching = (packet::load(p.k1) * surface + power + e2_two_minus_alpha) *
                             packet::load(beta_alpha_inverse_) +
                         packet::load(switching_gain) * switching;
  // J_dot nu_hat = r_hat dJ/dpsi nu_hat (the yaw rate is not measured: r_hat = nu_hat[3]).
  const double r_hat = nu_hat[3];
  const Vec4 jdot_nu = make_vec4(r_hat * (-s * nu_hat[0] - c * nu_hat[1]),
                                 r_hat * (c * nu_hat[0] - s * nu_hat[1]), 0.0, 0.0);
  // tau1 + tau2 + tau3 = M0 J^T (eta_d_ddot - J_dot nu_hat - reaching) + C0 nu + D0 nu + g0.
  const Vec4 desired_acceleration = reference.acceleration - jdot_nu - packet::to_vec4(reaching);
  out.bias_forces = model_.bias_forces(nu_hat);
  out.tau = model_.inertia().cwiseProduct(rotate_transposed(c, s, desired_acceleration)) +
            out.bias_forces;
  out.sliding_variable = packet::to_vec4(surface);
}

}  // namespace rovsmc
