// Excitation signals for open-loop runs (issue 27: the manoeuvre a user will run in the tank,
// simulated first): pulses (steps held for a duration), doublets, 3-2-1-1 doublets, linear
// chirps, PRBS and multisines, each on one DOF of tau or on one thruster's command, from
// start_time for `duration` seconds and zero outside. `preset: open_loop` adds them to its constant
// force or commands (presets.hpp, OpenLoopParameters; docs/identification.md, "Excitation
// signals").
//
// With tau' = t - start_time in [0, T), T = duration, A = amplitude:
//   pulse      A (a step, held for the duration)
//   doublet    +A for T/2, then -A
//   3211       +A, -A, +A, -A for 3, 2, 1 and 1 sevenths of T (the 3-2-1-1 of flight testing)
//   chirp      A sin(2 pi (f0 tau' + (f1 - f0) tau'^2 / (2 T))): a linear sweep f0 -> f1
//   prbs       +/-A from a maximal-length linear feedback shift register of order n (3..12),
//              one bit every T_b = 0.443 / f1 (the PRBS spectrum is 3 dB down at 0.443 / T_b),
//              n the smallest whose period (2^n - 1) T_b is at least 1 / f0; the sequence
//              repeats after its period; `seed` starts the register at another state (shift)
//   multisine  sum of K sines at f0 + (f1 - f0) k / (K - 1), k = 0..K-1 (f0 for K = 1), each of
//              amplitude A / sqrt(K), Schroeder's phases -pi k (k + 1) / K: the RMS of a sine of
//              amplitude A, at a low crest factor
// (Schroeder 1970; Ljung, System Identification, 2nd ed., Section 13.3; Tischler & Remple,
// Aircraft and Rotorcraft System Identification, Chapter 5, for the 3-2-1-1.)
#pragma once

#include <array>
#include <cstdint>

#include "rovsmc/dof.hpp"
#include "rovsmc/names.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

/// The waveform of an excitation.
enum class ExcitationSignal : unsigned char {
  pulse,
  doublet,
  doublet_3211,
  chirp,
  prbs,
  multisine
};

inline constexpr std::array<Named<ExcitationSignal>, 6> kExcitationSignals{{
    {"pulse", ExcitationSignal::pulse},
    {"doublet", ExcitationSignal::doublet},
    {"3211", ExcitationSignal::doublet_3211},
    {"chirp", ExcitationSignal::chirp},
    {"prbs", ExcitationSignal::prbs},
    {"multisine", ExcitationSignal::multisine},
}};

constexpr const auto& names_table(ExcitationSignal) {
  return kExcitationSignals;
}

/// Whether the waveform has a band (low_hz, high_hz): chirp, prbs and multisine.
constexpr bool has_band(ExcitationSignal s) {
  return s == ExcitationSignal::chirp || s == ExcitationSignal::prbs ||
         s == ExcitationSignal::multisine;
}

/// The most excitations of one open-loop controller, and of multisine components.
inline constexpr int kMaxExcitations = 8;
inline constexpr int kMaxMultisineComponents = 64;
/// The PRBS register's orders: periods of 7 to 4095 bits.
inline constexpr int kMinPrbsOrder = 3;
inline constexpr int kMaxPrbsOrder = 12;
/// T_b f1 of a PRBS: its spectrum is 3 dB down at f1.
inline constexpr double kPrbsBitBandwidth = 0.443;

/// One excitation (see the top of this header for each waveform). Immutable value.
struct ExcitationParameters {
  ExcitationSignal signal = ExcitationSignal::pulse;
  Dof channel = Dof::surge;  ///< the DOF of tau it is added to, when thruster is 0
  int thruster = 0;          ///< 1..N: added to that thruster's command (the layout's order)
  double amplitude = 0.0;    ///< A [N, N m]
  double start_time = 0.0;   ///< [s]
  double duration = 1.0;     ///< T [s], > 0
  double low_hz = 0.1;       ///< f0 [Hz] (chirp, prbs, multisine)
  double high_hz = 1.0;      ///< f1 [Hz] (chirp, prbs, multisine)
  int components = 8;        ///< K (multisine)
  std::uint64_t seed = 0;    ///< the PRBS register's starting shift
};

/// The order of the PRBS register for a band: the smallest n >= kMinPrbsOrder with
/// (2^n - 1) T_b >= 1 / low_hz, T_b = kPrbsBitBandwidth / high_hz; kMaxPrbsOrder + 1 when even
/// the largest register is too short (the reader refuses that band).
int prbs_order(double low_hz, double high_hz);

/// One excitation, evaluated: its tables (a PRBS's bits, a multisine's frequencies and phases)
/// computed once at construction. Fixed size, no allocation; value() is real-time safe.
class Excitation {
 public:
  Excitation() = default;
  explicit Excitation(const ExcitationParameters& parameters);

  const ExcitationParameters& parameters() const { return parameters_; }
  /// The signal at time t [s] (zero outside [start_time, start_time + duration)).
  double value(double t) const;

 private:
  ExcitationParameters parameters_;
  double bit_time_ = 1.0;                 // T_b [s] (prbs)
  std::int64_t period_bits_ = 1;          // 2^n - 1 (prbs)
  std::array<std::uint64_t, 64> bits_{};  // the register's output, bit k of word k/64
  std::array<double, kMaxMultisineComponents> omega_{};  // 2 pi f_k [rad/s]
  std::array<double, kMaxMultisineComponents> phase_{};  // Schroeder's phases [rad]
  double component_amplitude_ = 0.0;                     // A / sqrt(K)
};

/// A controller's excitations, evaluated: the sums on the four DOF of tau and on the thrusters.
class ExcitationSet {
 public:
  ExcitationSet() = default;
  /// The first `count` (<= kMaxExcitations) of `excitations`.
  ExcitationSet(const std::array<ExcitationParameters, kMaxExcitations>& excitations, int count);

  int count() const { return count_; }
  /// Adds each DOF excitation's value at t to `tau` and each thruster excitation's to `thrust`.
  void add(double t, Vec4& tau, ThrustVector& thrust) const;

 private:
  std::array<Excitation, kMaxExcitations> excitations_{};
  int count_ = 0;
};

}  // namespace rovsmc
