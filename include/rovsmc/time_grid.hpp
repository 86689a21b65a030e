// The simulation's time grid: the time of step k on a fixed step h, and the rule for an interval
// that is a whole number of steps (the scenario's duration, log interval and a sampled
// controller's period, the sensor's period and latency, Plant::steps_in).
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace rovsmc {

/// An interval dt is a whole number of steps h when n = dt / h is within this relative
/// tolerance of an integer: |n - round(n)| <= kWholeStepsTolerance n.
inline constexpr double kWholeStepsTolerance = 1e-9;
/// The rule as messages state it (tested against kWholeStepsTolerance).
inline constexpr std::string_view kWholeStepsRule = "relative tolerance 1e-9";

/// Whether n, an interval over the step, is a whole number of steps (kWholeStepsTolerance);
/// false for NaN. The callers bound n themselves (at least 1, at most what they can count).
inline bool whole_steps(double n) {
  return std::abs(n - std::round(n)) <= kWholeStepsTolerance * n;
}

/// The time grid of step h: t_k = k / (1/h) when 1/h is an integer (so 0.001 prints as
/// 0.001), k h otherwise. The choice is made once, at construction.
class TimeGrid {
 public:
  explicit TimeGrid(double h);
  double step() const { return step_; }
  double time(std::int64_t k) const {
    return divide_ ? static_cast<double>(k) / rate_ : static_cast<double>(k) * step_;
  }

 private:
  double step_;
  double rate_;  // round(1/h), used when divide_
  bool divide_;
};

/// Time of step k on a grid of step h: TimeGrid(h).time(k).
double grid_time(std::int64_t k, double h);

}  // namespace rovsmc
