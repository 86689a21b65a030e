// A switching gain that is either fixed or adapted on-line with leakage (sigma modification):
//
//   k_hat_dot = p (-eps k_hat + |s|)                 eqs. (16)/(36) for gamma2, (40) for K
//
// The gain is always a state of the closed loop; a fixed gain is one whose derivative is zero,
// so the observer and the control law read the same value in both cases.
#pragma once

#include <cstdint>

#include "rovsmc/packet.hpp"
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

  /// d/dt of the gain, given its current value and the signal s that drives it. Without a
  /// branch: a fixed gain's rate p (-eps k_hat + |s|) is masked to +0, bit for bit the zero of
  /// a gain that does not move, whatever s (a non-finite s included).
  [[gnu::always_inline]] Vec4 derivative(const Vec4& gain, const Vec4& s) const {
    const packet::Real4 rate_of_change =
        packet::load(rate) *
        (packet::abs(packet::load(s)) - packet::load(leakage) * packet::load(gain));
    const packet::Mask4 moves = packet::Mask4{} - static_cast<std::int64_t>(adaptive);
    return packet::to_vec4(packet::select(moves, rate_of_change, packet::broadcast(0.0)));
  }
};

}  // namespace rovsmc
