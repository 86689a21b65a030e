// Levant's robust exact differentiator, first order (a second-order sliding mode), one per DOF
// on the measured earth-fixed position y = eta_m (A. Levant, "Higher-order sliding modes,
// differentiation and output-feedback control", Int. J. Control 76 (2003), the recursive
// differentiator with n = 1). With e = z0 - y:
//
//   z0_dot = -lambda1 L^(1/2) |e|^(1/2) sgn(e) + z1
//   z1_dot = -lambda0 L sgn(e)
//
// L bounds the second derivative of the signal, |y''| <= L per DOF [m/s^2, rad/s^2] (the
// Lipschitz constant of y'). Without noise z0 = y and z1 = y' after a finite time; with the
// measurement sampled every tau, |z0 - y| = O(L tau^2) and |z1 - y'| = O(L tau); with noise of
// magnitude eps, |z1 - y'| = O((L eps)^(1/2)) (Levant 2003's accuracy results, from the
// homogeneity of the error dynamics; docs/estimators.md says what was checked against the text).
// The estimate of the earth-fixed velocity eta_dot is z1 (continuous: the derivative of z1 is
// bounded); the body-fixed nu_hat = J(psi_m)^T z1 with the measured heading.
//
// Two forms, the same equations: derivative() for the RK4 loop (as Observer::derivative), and
// step(), the explicit Euler update of one sample period, which is the sampled differentiator
// whose accuracy Levant states (and what Mojallizadeh's toolbox runs as E_STD). The right-hand
// side is discontinuous at e = 0: RK4 over a step with y held does not keep its fourth order
// there, and the sliding accuracy is that of the step, as for Euler (docs/estimators.md).
// Real-time safe: no allocation, no exceptions.
#pragma once

#include <cmath>
#include <optional>

#include "rovsmc/parameter_problem.hpp"
#include "rovsmc/types.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Defaults: Levant's (2003) gains for n = 1, lambda1 = 1.5 and lambda0 = 1.1 (his recommended
/// set lambda0 = 1.1, lambda1 = 1.5, lambda2 = 2, ... scaled by L^(1/(n-i+1))).
struct LevantParameters {
  /// L: bound of |y''| per DOF [m/s^2 (x, y, z), rad/s^2 (psi)], > 0. The default 1 is a margin
  /// of 5.6 over the paper's ANTSMC run (sup |eta_ddot| 0.18 on x: docs/estimators.md); set it
  /// for the vehicle and the manoeuvre.
  Vec4 lipschitz = Vec4::Constant(1.0);
  double lambda1 = 1.5;  ///< gain of the |e|^(1/2) term, > 0
  double lambda0 = 1.1;  ///< gain of the sgn(e) term, > 0
};

/// The first invalid field of `parameters` (every value finite, each > 0), or none.
std::optional<ParameterProblem> levant_problem(const LevantParameters& parameters);

/// The differentiator's evolving quantities, earth-fixed.
struct LevantState {
  Vec4 z0 = Vec4::Zero();  ///< estimate of y, the position [m, rad]
  Vec4 z1 = Vec4::Zero();  ///< estimate of y', the earth-fixed velocity eta_dot [m/s, rad/s]
};

/// Evaluates the differentiator. Immutable.
class LevantDifferentiator {
 public:
  /// Throws std::invalid_argument with levant_problem()'s text.
  explicit LevantDifferentiator(const LevantParameters& parameters = {});

  const LevantParameters& parameters() const { return parameters_; }

  /// z0 = y (the first measurement), z1 = the earth-fixed velocity guess (zero by default).
  static LevantState initial_state(const Vec4& y, const Vec4& eta_dot = Vec4::Zero()) {
    return {y, eta_dot};
  }

  /// Time derivative of the state for the measured position y [m, rad].
  void derivative(const LevantState& state, const Vec4& y, LevantState& rate) const noexcept {
    const Vec4 e = state.z0 - y;
    const Vec4 sign = sgn(e);
    rate.z0 = state.z1 - root_gain_.cwiseProduct(signed_root(e));
    rate.z1 = -sign_gain_.cwiseProduct(sign);
  }

  /// One sample period tau [s] with y held: the explicit Euler step of derivative(), the
  /// discrete differentiator of Levant's sampled accuracy.
  void step(LevantState& state, const Vec4& y, double tau) const noexcept {
    LevantState rate;
    derivative(state, y, rate);
    state.z0 += tau * rate.z0;
    state.z1 += tau * rate.z1;
  }

  /// The earth-fixed velocity estimate eta_dot_hat = z1 [m/s, rad/s].
  static const Vec4& earth_velocity(const LevantState& state) { return state.z1; }
  /// The body-fixed nu_hat = J(psi_m)^T z1, with the cosine and sine of the measured heading.
  static Vec4 body_velocity(const LevantState& state, double cos_psi, double sin_psi) {
    return rotate_transposed(cos_psi, sin_psi, state.z1);
  }

 private:
  /// |e|^(1/2) sgn(e) per DOF (0 at e = 0).
  static Vec4 signed_root(const Vec4& e) {
    Vec4 out;
    for (int i = 0; i < kDof; ++i) out[i] = std::copysign(std::sqrt(std::abs(e[i])), e[i]);
    return out;
  }

  LevantParameters parameters_;
  Vec4 root_gain_;  // lambda1 L^(1/2)
  Vec4 sign_gain_;  // lambda0 L
};

}  // namespace rovsmc
