#include "rovsmc/sensor.hpp"

#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "number_text.hpp"
#include "rovsmc/random.hpp"
#include "rovsmc/time_grid.hpp"
#include "scenario_fields.hpp"

namespace rovsmc {

namespace {

// Sample periods and latencies longer than this many steps are refused (int64 step counts).
constexpr double kMaxSteps = 1e15;

using detail::rounded_text;
using detail::shortest_text;

}  // namespace

std::optional<SensorProblem> sensor_problem(const SensorParameters& p, double step,
                                            std::string_view step_name) {
  const std::string h_name(step_name);
  if (!(std::isfinite(step) && step > 0.0)) {
    return SensorProblem{h_name, shortest_text(step) + " is out of range", h_name + " > 0"};
  }
  // Each field's range: the scenario's rules (scenario_fields.hpp).
  detail::RangeCheck check;
  detail::fields(check, p);
  if (check.problem) {
    return SensorProblem{check.problem->field, check.problem->problem, check.problem->allowed};
  }

  const std::string h_text = h_name + " = " + shortest_text(step);
  std::int64_t period = 1;
  if (p.rate_hz > 0.0) {
    const double n = 1.0 / p.rate_hz / step;  // plant steps per sample period
    if (n < 1.0 - kWholeStepsTolerance) {
      return SensorProblem{"rate_hz",
                           shortest_text(p.rate_hz) + " is faster than one sample per " + h_text +
                               " (" + rounded_text(1.0 / step) + " Hz)",
                           "0 < rate_hz <= 1 / " + h_name + ", or 0 (a sample every plant step)"};
    }
    if (n > kMaxSteps) {
      return SensorProblem{"rate_hz",
                           shortest_text(p.rate_hz) + " is too slow: its period is " +
                               rounded_text(n) + " steps of " + h_text,
                           "a period of at most 1e15 steps"};
    }
    if (!whole_steps(n)) {
      const double faster = 1.0 / (std::ceil(n) * step);
      const double slower = 1.0 / (std::floor(n) * step);
      return SensorProblem{"rate_hz",
                           shortest_text(p.rate_hz) + " Hz has a period 1 / rate_hz of " +
                               rounded_text(n) + " steps of " + h_text + ", not a whole number",
                           "0 (a sample every plant step) or 1 / (n " + h_name +
                               ") for an integer n >= 1 (" + std::string(kWholeStepsRule) +
                               "), e.g. " + rounded_text(faster) + " or " + rounded_text(slower)};
    }
    period = static_cast<std::int64_t>(std::llround(n));
  }

  std::int64_t latency = 0;
  if (p.latency > 0.0) {
    const double n = p.latency / step;
    if (n > kMaxSteps) {
      return SensorProblem{
          "latency",
          shortest_text(p.latency) + " is too long: " + rounded_text(n) + " steps of " + h_text,
          "at most 1e15 steps"};
    }
    if (!whole_steps(n)) {
      const double below = std::floor(n) * step;
      const double above = std::ceil(n) * step;
      return SensorProblem{
          "latency",
          shortest_text(p.latency) + " is not an integer multiple of " + h_text + " (" +
              rounded_text(n) + " steps)",
          "an integer multiple of " + h_name + " (" + std::string(kWholeStepsRule) + "), e.g. " +
              (below > 0.0 ? rounded_text(below) + " or " : std::string()) + rounded_text(above)};
    }
    latency = static_cast<std::int64_t>(std::llround(n));
  }

  // Samples held at once: the one delivered and those taken since, ceil(L / P) of them.
  const std::int64_t in_flight = (latency + period - 1) / period + 1;
  if (in_flight > kMaxSamplesInFlight) {
    const double longest = static_cast<double>((kMaxSamplesInFlight - 1) * period) * step;
    return SensorProblem{"latency",
                         shortest_text(p.latency) + " s keeps " + std::to_string(in_flight) +
                             " samples in flight (sample period " + std::to_string(period) +
                             " steps, " + h_text + ")",
                         "latency <= " + std::to_string(kMaxSamplesInFlight - 1) +
                             " sample periods = " + rounded_text(longest) +
                             " s (a lower rate_hz allows a longer latency)"};
  }
  return std::nullopt;
}

SensorTiming sensor_timing(const SensorParameters& p, double step) {
  if (const auto problem = sensor_problem(p, step)) {
    // The step is the plant's, not a sensor field.
    const std::string field = problem->field == "step" ? "step" : "sensor." + problem->field;
    throw std::invalid_argument(field + ": " + problem->problem + "; allowed: " + problem->allowed);
  }
  SensorTiming timing;
  if (p.rate_hz > 0.0) timing.period_steps = std::llround(1.0 / p.rate_hz / step);
  if (p.latency > 0.0) timing.latency_steps = std::llround(p.latency / step);
  return timing;
}

PositionSensor::PositionSensor(const SensorParameters& parameters, double step)
    : parameters_(parameters), timing_(sensor_timing(parameters, step)) {
  reset();
}

void PositionSensor::reset() {
  for (Vec4& m : in_flight_) m.setZero();
  delivered_ = -1;
  measurement_.setZero();
}

Vec4 PositionSensor::reading(std::int64_t j, const Vec4& true_eta) const noexcept {
  const SensorParameters& p = parameters_;
  Vec4 m = true_eta;
  for (int i = 0; i < kDof; ++i) {
    if (p.bias[i] != 0.0) m[i] += p.bias[i];
    if (p.noise_std[i] != 0.0) {
      m[i] += p.noise_std[i] * counter_normal(p.seed, static_cast<std::uint64_t>(j),
                                              static_cast<std::uint64_t>(i), 0);
    }
    if (p.quantization[i] > 0.0) m[i] = p.quantization[i] * std::round(m[i] / p.quantization[i]);
  }
  return m;
}

void PositionSensor::step(std::int64_t k, const Vec4& true_eta) noexcept {
  assert(k >= 0);
  const std::int64_t period = timing_.period_steps;
  if (k % period == 0) {
    const std::int64_t j = k / period;
    Vec4& slot = in_flight_[static_cast<std::size_t>(j % kMaxSamplesInFlight)];
    slot = reading(j, true_eta);
    if (j == 0) {  // the reading before the first delivery
      measurement_ = slot;
      delivered_ = 0;
    }
  }
  if (k >= timing_.latency_steps) {
    const std::int64_t due = (k - timing_.latency_steps) / period;
    if (due > delivered_) {
      measurement_ = in_flight_[static_cast<std::size_t>(due % kMaxSamplesInFlight)];
      delivered_ = due;
    }
  }
}

}  // namespace rovsmc
