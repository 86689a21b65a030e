// The position sensor: what the observer gets instead of the true eta. A real ROV measures
// depth with a pressure sensor and x, y, psi with a positioning system and a compass; their
// readings are noisy, biased, quantized, sampled at a finite rate and arrive late. Per sample j,
// taken at plant step k = j P (P plant steps per sample period) from the true eta(k h):
//
//   m_j = Q(eta(j P h) + bias + noise_std . n_j),   n_j ~ N(0, I) independent per DOF
//   Q(x) = q round(x / q) per DOF (q = quantization; ties away from zero; q = 0: Q(x) = x)
//
// and m_j is delivered L plant steps later (L h = latency), then held until the next delivery.
// n_j is a pure function of (seed, j, DOF) (random.hpp), so sample j reads the same whatever
// else happens in the run. Before the first delivery (t < latency) the reading is m_0, as if
// the vehicle had rested at eta(0) before t = 0. See docs/sensors.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "rovsmc/types.hpp"

namespace rovsmc {

/// A measured-position sensor. The defaults are the ideal sensor: the true eta at every step.
struct SensorParameters {
  Vec4 noise_std = Vec4::Zero();     ///< white Gaussian noise per sample, std [m, rad], >= 0
  Vec4 bias = Vec4::Zero();          ///< constant offset [m, rad]
  Vec4 quantization = Vec4::Zero();  ///< resolution q [m, rad], >= 0; 0: none
  double rate_hz = 0.0;    ///< samples per second, 1 / (n step); 0: a sample every plant step
  double latency = 0.0;    ///< sampling to delivery [s], an integer multiple of the step, >= 0
  std::uint64_t seed = 1;  ///< of the noise

  /// True when the sensor changes nothing: measurement() is the true eta of the same step.
  bool ideal() const {
    return (noise_std.array() == 0.0).all() && (bias.array() == 0.0).all() &&
           (quantization.array() == 0.0).all() && rate_hz == 0.0 && latency == 0.0;
  }
};

/// Most samples taken and not yet superseded by a later delivery; the ring buffer's size.
/// Bounds latency to kMaxSamplesInFlight - 1 sample periods (at a sample every step of 0.2 ms,
/// 0.2046 s; at 10 Hz, 102.3 s).
inline constexpr int kMaxSamplesInFlight = 1024;

/// The sensor's clock on the plant's step grid.
struct SensorTiming {
  std::int64_t period_steps = 1;   ///< P: plant steps per sample period
  std::int64_t latency_steps = 0;  ///< L: plant steps from sampling to delivery
};

/// Why parameters are invalid for a plant step: the field ("noise_std[2]", "rate_hz",
/// "latency"), what is wrong with its value and what is allowed.
struct SensorProblem {
  std::string field;
  std::string problem;
  std::string allowed;
};

/// The first problem of `parameters` with plant step `step` [s], or none. Every value finite;
/// noise_std, quantization, rate_hz, latency >= 0; the rate's period 1 / rate_hz and the
/// latency integer multiples of `step` (whole_steps, time_grid.hpp; they are rounded to the
/// nearest multiple); ceil(L / P) + 1 <= kMaxSamplesInFlight. `step_name` names the step in
/// messages.
std::optional<SensorProblem> sensor_problem(const SensorParameters& parameters, double step,
                                            std::string_view step_name = "step");

/// The timing of valid parameters. Throws std::invalid_argument naming the field, its value and
/// the allowed range when sensor_problem finds one.
SensorTiming sensor_timing(const SensorParameters& parameters, double step);

/// The sensor as the plant's step loop drives it: step(k, eta(k h)) for k = 0, 1, 2, ... in
/// order, then measurement() is what the observer sees over [k h, (k + 1) h). Real-time safe
/// after construction: step() neither allocates nor throws (the samples in flight are a ring
/// buffer inside the object).
class PositionSensor {
 public:
  /// Validates `parameters` for plant step `step` [s]; throws std::invalid_argument.
  PositionSensor(const SensorParameters& parameters, double step);

  const SensorParameters& parameters() const { return parameters_; }
  const SensorTiming& timing() const { return timing_; }

  /// Back to before step(0): nothing sampled, measurement() zero.
  void reset();

  /// Plant step k (t = k h) with the true position `true_eta` at t [m, rad]: takes sample
  /// j = k / P when P divides k, then delivers sample (k - L) / P when it is due. Call once per
  /// k, in order from k = 0 (after construction or reset()).
  void step(std::int64_t k, const Vec4& true_eta) noexcept;

  /// The latest delivered reading [m, rad], held between deliveries; m_0 before the first
  /// delivery; zero before step(0).
  const Vec4& measurement() const { return measurement_; }

  /// Index j of the sample measurement() holds (0 before the first delivery); -1 before step(0).
  std::int64_t delivered_sample() const { return delivered_; }

  /// The reading m_j of sample j of a true position `true_eta` (noise of (seed, j), bias, then
  /// quantization). Per DOF a zero bias or noise_std adds nothing, so the ideal sensor returns
  /// true_eta bit for bit (-0 included).
  Vec4 reading(std::int64_t j, const Vec4& true_eta) const noexcept;

 private:
  SensorParameters parameters_;
  SensorTiming timing_;
  std::array<Vec4, kMaxSamplesInFlight> in_flight_;  ///< m_j at j mod kMaxSamplesInFlight
  std::int64_t delivered_ = -1;
  Vec4 measurement_ = Vec4::Zero();
};

}  // namespace rovsmc
