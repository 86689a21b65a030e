// A switching gain that is either fixed or adapted on-line with leakage (sigma modification):
//
//   k_hat_dot = p (-eps k_hat + |s|)                 eqs. (16)/(36) for gamma2, (40) for K
//
// The gain is always a state of the closed loop; a fixed gain is one whose derivative is zero,
// so the observer and the control law read the same value in both cases.
#pragma once

#include "rovsmc/types.hpp"

namespace rovsmc {

/// Parameters of one per-DOF switching gain.
struct GainLaw {
  bool adaptive = false;
  Vec4 initial = Vec4::Zero();  ///< k(0); for a fixed gain, its value
  Vec4 rate = Vec4::Zero();     ///< p (adaptive only), > 0
  Vec4 leakage = Vec4::Zero();  ///< eps (adaptive only), > 0

  /// A gain that stays at `value`.
  static GainLaw fixed(const Vec4& value) { return {false, value, Vec4::Zero(), Vec4::Zero()}; }
  /// k_hat_dot = rate (-leakage k_hat + |s|), from k_hat(0) = initial.
  static GainLaw adapted(const Vec4& rate, const Vec4& leakage, const Vec4& initial) {
    return {true, initial, rate, leakage};
  }

  /// d/dt of the gain, given its current value and the signal s that drives it. `Adaptive`:
  /// -1 reads `adaptive`; 0 or 1 states it at compile time (compiled_configuration.hpp).
  template <int Adaptive = -1>
  Vec4 derivative(const Vec4& gain, const Vec4& s) const {
    if constexpr (Adaptive == 0) {
      return Vec4::Zero();
    } else {
      if (Adaptive < 0 && !adaptive) return Vec4::Zero();
      return rate.cwiseProduct(s.cwiseAbs() - leakage.cwiseProduct(gain));
    }
  }
};

}  // namespace rovsmc
