#include "rovsmc/simulation.hpp"

#include <cmath>

#include "rovsmc/rk4.hpp"

namespace rovsmc {

std::int64_t SimulationSettings::steps() const {
  return static_cast<std::int64_t>(std::llround(duration / step));
}

std::int64_t SimulationSettings::log_every() const {
  return static_cast<std::int64_t>(std::llround(log_interval / step));
}

double grid_time(std::int64_t k, double h) {
  const double rate = 1.0 / h;
  const double whole = std::round(rate);
  if (std::abs(rate - whole) <= 1e-9 * whole) return static_cast<double>(k) / whole;
  return static_cast<double>(k) * h;
}

namespace {

// First component that is non-finite or beyond the limit, or -1. One pass; NaN fails `<`.
int first_fault(const ClosedLoopState& x, double limit) {
  if ((x.x.array().abs() < limit).all()) return -1;
  for (int i = 0; i < kStateSize; ++i) {
    if (!(std::abs(x.x[i]) < limit)) return i;
  }
  return -1;
}

}  // namespace

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink) {
  const double h = settings.step;
  const std::int64_t n = settings.steps();
  const std::int64_t log_every = settings.log_every();

  SimulationResult result;
  MetricsAccumulator metrics(loop.thrusters(), settings.settling_time, settings.convergence_band,
                             settings.observer_convergence_band);
  ClosedLoopState x = loop.initial_state(initial);
  ClosedLoopState k1, k2, k3, k4, scratch;
  ClosedLoopOutputs outputs;        // at the start of the current step (stage 1)
  ClosedLoopOutputs stage_outputs;  // stages 2-4, discarded
  bool first_stage = true;
  const auto rhs = [&](double t, const ClosedLoopState& state, ClosedLoopState& rate) {
    loop.derivative(t, state, rate, first_stage ? outputs : stage_outputs);
    first_stage = false;
  };

  for (std::int64_t k = 0; k < n; ++k) {
    const double t = grid_time(k, h);
    const ClosedLoopState x_k = x;
    first_stage = true;
    rk4_step(rhs, t, h, x, k1, k2, k3, k4, scratch);
    metrics.add(t, x_k, outputs, h);
    if (sink != nullptr && k % log_every == 0) sink->write({t, &x_k, &outputs});

    if (const int bad = first_fault(x, settings.divergence_limit); bad >= 0) {
      result.ok = false;
      result.fault = {grid_time(k + 1, h), bad, x.x[bad]};
      result.final_state = x;
      result.final_time = result.fault.time;
      result.metrics = metrics.finish(x_k, t);
      return result;
    }
    if (sink != nullptr && (k + 1) % kStopPollSteps == 0 && sink->stop_requested()) {
      result.ok = false;
      result.interrupted = true;
      result.final_state = x;
      result.final_time = grid_time(k + 1, h);
      result.metrics = metrics.finish(x_k, t);
      return result;
    }
  }

  // The last instant: outputs at the final state, logged and counted (no step follows it).
  const double t_end = grid_time(n, h);
  loop.derivative(t_end, x, k1, outputs);
  metrics.add(t_end, x, outputs, 0.0);
  if (sink != nullptr && n % log_every == 0) sink->write({t_end, &x, &outputs});
  result.final_state = x;
  result.final_time = t_end;
  result.metrics = metrics.finish(x, t_end);
  return result;
}

}  // namespace rovsmc
