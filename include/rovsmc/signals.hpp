// Time signals of the scenario: the reference trajectory eta_d(t) and the disturbance d(t).
//
// Each DOF is offset + amplitude sin(2 pi frequency t + phase); amplitude 0 (or frequency 0)
// gives a constant. Section IV uses eta_d = 0.1 sin(0.1 pi t) and d = 0.1 sin(0.2 pi t) on all
// four DOF.
#pragma once

#include "rovsmc/types.hpp"

namespace rovsmc {

/// A sine per DOF. Units follow the DOF: m or rad for a reference, N or N m for a disturbance.
struct SineParameters {
  Vec4 amplitude = Vec4::Zero();
  Vec4 frequency_hz = Vec4::Zero();  ///< [Hz]
  Vec4 phase = Vec4::Zero();         ///< [rad]
  Vec4 offset = Vec4::Zero();
};

/// The same sine, amplitude sin(2 pi frequency_hz t), on all four DOF.
inline SineParameters uniform_sine(double amplitude, double frequency_hz) {
  SineParameters p;
  p.amplitude.setConstant(amplitude);
  p.frequency_hz.setConstant(frequency_hz);
  return p;
}

/// Value and first two time derivatives of a signal at one instant.
struct SignalSample {
  Vec4 value;
  Vec4 rate;          ///< d/dt
  Vec4 acceleration;  ///< d^2/dt^2
};

/// The sine and cosine of each DOF's angle (omega t + phase, or omega delay) at one instant.
struct SinePhase {
  Vec4 sine = Vec4::Zero();
  Vec4 cosine = Vec4::Ones();
};

/// Evaluates a per-DOF sine and its analytic derivatives. Immutable.
class SineSignal {
 public:
  explicit SineSignal(const SineParameters& parameters = {});

  const SineParameters& parameters() const { return parameters_; }

  /// Value only (one sine per distinct angle).
  Vec4 value(double t) const;
  /// Value, rate and acceleration (one sine and one cosine per distinct angle).
  SignalSample sample(double t) const;

  /// sin and cos of omega t + phase, one std::sin and std::cos per distinct angle:
  /// sample(phase(t)) is sample(t) and value(phase(t)) is value(t), bit for bit.
  SinePhase phase(double t) const;
  /// sin and cos of omega delay: the rotation that advances a phase by `delay` [s].
  SinePhase rotation(double delay) const;
  /// The phase `rotation` later, by the angle-addition formulas (no trigonometry):
  /// sin(a + b) = sin a cos b + cos a sin b,  cos(a + b) = cos a cos b - sin a sin b.
  static SinePhase advanced(const SinePhase& phase, const SinePhase& rotation) {
    using packet::load;
    const packet::Real4 s = load(phase.sine), c = load(phase.cosine);
    const packet::Real4 rs = load(rotation.sine), rc = load(rotation.cosine);
    return {packet::to_vec4(s * rc + c * rs), packet::to_vec4(c * rc - s * rs)};
  }
  /// Value, rate and acceleration at the instant of `phase`: offset + a sin, a omega cos and
  /// -a omega^2 sin.
  SignalSample sample(const SinePhase& phase) const {
    using packet::load;
    const packet::Real4 s = load(phase.sine);
    return {packet::to_vec4(load(parameters_.offset) + load(parameters_.amplitude) * s),
            packet::to_vec4(load(amplitude_omega_) * load(phase.cosine)),
            packet::to_vec4(load(minus_amplitude_omega2_) * s)};
  }
  /// Value at the instant of `phase`.
  Vec4 value(const SinePhase& phase) const {
    return packet::to_vec4(packet::load(parameters_.offset) +
                           packet::load(parameters_.amplitude) * packet::load(phase.sine));
  }

 private:
  SineParameters parameters_;
  Vec4 omega_;                   // 2 pi f [rad/s]
  Vec4 amplitude_omega_;         // a omega
  Vec4 minus_amplitude_omega2_;  // (-a omega) omega
  // sin and cos of angle(i) for each DOF, one evaluation per distinct angle.
  template <class Angle>
  SinePhase evaluate(Angle angle) const;
  // DOF i takes its sine and cosine from DOF same_angle_[i] <= i, the first with the same
  // frequency and phase (bit for bit: then the angles are equal too). Section IV: all 0.
  Eigen::Matrix<int, kDof, 1> same_angle_;
};

}  // namespace rovsmc
