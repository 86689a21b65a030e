#include "rovsmc/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "rovsmc/output_file.hpp"
#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/sensor.hpp"
#include "simulation_loop.hpp"

namespace rovsmc {

std::string describe(const NumericalFault& fault, double divergence_limit) {
  if (fault.state_index == kControllerOutputFault) {
    return "at t = " + format_double(fault.time) + " s: the plugin's output was refused: " +
           plugin_fault_text(static_cast<PluginFault>(static_cast<int>(fault.value)));
  }
  return "at t = " + format_double(fault.time) + " s: " + state_name(fault.state_index) + " = " +
         format_double(fault.value) +
         " (non-finite or beyond simulation.divergence_limit = " + format_double(divergence_limit) +
         ")";
}

std::int64_t SimulationSettings::steps() const {
  return static_cast<std::int64_t>(std::llround(duration / step));
}

std::int64_t SimulationSettings::log_every() const {
  return static_cast<std::int64_t>(std::llround(log_interval / step));
}

TimeGrid::TimeGrid(double h) : step_(h), rate_(std::round(1.0 / h)) {
  divide_ = std::abs(1.0 / h - rate_) <= 1e-9 * rate_;
}

double grid_time(std::int64_t k, double h) {
  return TimeGrid(h).time(k);
}

StageTimeSignals::StageTimeSignals(const ClosedLoop& loop, double step) : loop_(loop), grid_(step) {
  for (int j = 0; j < static_cast<int>(rotations_.size()); ++j) {
    const double delay = static_cast<double>(j) * (0.5 * step);
    rotations_[j] = {loop.reference().rotation(delay), loop.disturbance().rotation(delay)};
  }
}

inline void StageTimeSignals::stage(const Phases& rotation, TimeSignals& signals) const {
  loop_.time_signals(SineSignal::advanced(anchor_.reference, rotation.reference),
                     SineSignal::advanced(anchor_.disturbance, rotation.disturbance), signals);
}

void StageTimeSignals::at_step(std::int64_t k, TimeSignals& start, TimeSignals& middle,
                               TimeSignals& end) {
  const std::int64_t offset = k % kAnchorEvery;
  if (k - offset != anchor_step_) {
    anchor_step_ = k - offset;
    const double t = grid_.time(anchor_step_);
    anchor_ = {loop_.reference().phase(t), loop_.disturbance().phase(t)};
  }
  const auto j = static_cast<std::size_t>(2 * offset);
  stage(rotations_[j], start);
  stage(rotations_[j + 1], middle);
  stage(rotations_[j + 2], end);
}

void StageTimeSignals::advance_to(std::int64_t k) {
  const auto offset = static_cast<std::size_t>(static_cast<std::uint64_t>(k) % kAnchorEvery);
  if (k == step_ + 1 && offset != 0) [[likely]] {
    // The same anchor as step k - 1, whose end is rotations_[2 offset] from it: this start.
    signals_[0] = signals_[2];
    stage(rotations_[2 * offset + 1], signals_[1]);
    stage(rotations_[2 * offset + 2], signals_[2]);
  } else {
    at_step(k, signals_[0], signals_[1], signals_[2]);
  }
  step_ = k;
  // RK4's stage times (rk4_step: t, t + h/2, t + h), the open-loop controller's clock.
  const double t = grid_.time(k);
  const double h = grid_.step();
  signals_[0].time = t;
  signals_[1].time = t + 0.5 * h;
  signals_[2].time = t + h;
  if (loop_.has_current()) [[unlikely]] {
    for (TimeSignals& signals : signals_) signals.current = loop_.current().at(signals.time);
  }
}

namespace {

using detail::Measurement;

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink, bool compiled) {
  if (loop.parameters().controller.law_type == LawType::external) {
    throw std::invalid_argument(
        "simulate: the controller has law.type external, a law the host supplies (Python's "
        "rovsmc.simulate/study/tune with controller=...), and none is given");
  }
  Measurement measurement(loop, settings.step);
  if (compiled && loop.configuration().compiled) {
    // The body compiled for the loop's configuration (simulation_loop.hpp), in the translation
    // unit of its thruster bucket.
    SimulationResult result;
    bool ran = false;
    detail::with_thruster_bucket(loop.configuration().thruster_bucket, [&]<int Bucket>() {
      ran = detail::run_compiled<Bucket>(loop, measurement, initial, settings, sink, result);
    });
    if (ran) return result;
  }
  if (!loop.parameters().controller.paper_composition()) {
    detail::CompositionPolicy controller(loop, measurement, initial, settings.step);
    return detail::simulation_loop(loop, measurement, controller, initial, settings, sink);
  }
  if (loop.parameters().sampling.sampled()) {
    detail::ZeroOrderHoldKernel<0> controller(loop, measurement, initial, settings.step);
    return detail::simulation_loop(loop, measurement, controller, initial, settings, sink);
  }
  return detail::run_continuous<RunTime>(loop, measurement, initial, settings, sink);
}

}  // namespace

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink) {
  return simulate(loop, initial, settings, sink, true);
}

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, ExternalLaw& law, LogSink* sink) {
  if (!external_law(loop.parameters().controller.law_type)) {
    throw std::invalid_argument(
        "simulate with an external law: the loop's controller has law.type " +
        std::string(name(loop.parameters().controller.law_type)) + ", not plugin or external");
  }
  Measurement measurement(loop, settings.step);
  detail::CompositionPolicy controller(loop, measurement, initial, settings.step, &law);
  return detail::simulation_loop(loop, measurement, controller, initial, settings, sink);
}

namespace detail {
SimulationResult simulate_run_time_body(const ClosedLoop& loop, const InitialConditions& initial,
                                        const SimulationSettings& settings, LogSink* sink) {
  return simulate(loop, initial, settings, sink, false);
}
}  // namespace detail

}  // namespace rovsmc
