#include "rovsmc/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "rovsmc/rk4.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/sensor.hpp"

namespace rovsmc {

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
}

namespace {

// First component that is non-finite or beyond the limit, or -1. NaN fails `<`.
int first_fault(const ClosedLoopState& x, double limit) {
  // One packet test per four components first; the search only runs on a fault.
  static_assert(kStateSize % 4 == 0);
  const packet::Real4 bound = packet::broadcast(limit);
  packet::Mask4 inside = packet::abs(packet::load(x.x.data())) < bound;
  for (int i = 4; i < kStateSize; i += 4) {
    inside &= packet::abs(packet::load(x.x.data() + i)) < bound;
  }
  if (packet::all(inside)) return -1;
  for (int i = 0; i < kStateSize; ++i) {
    if (!(std::abs(x.x[i]) < limit)) return i;
  }
  return -1;
}

// The two ways the controller runs, as policies of the one simulation loop below.
//
// sample(k, t, x): called before step k (and once at the end, k = n) with the state at t; may
// update the controller's part of x. rhs(signals, x, dx, out): the closed loop's right-hand
// side. final_outputs(signals, x, out): the outputs at the last instant.

// The measured position the controller sees (sensor.hpp): with the ideal sensor, the true eta
// of the state itself (the paper; no copy, bit for bit); otherwise the sensor's latest
// delivered reading, advanced once per plant step and held over the step's RK4 stages.
class Measurement {
 public:
  Measurement(const ClosedLoop& loop, double step)
      : ideal_(loop.parameters().sensor.ideal()), sensor_(loop.parameters().sensor, step) {}
  bool ideal() const { return ideal_; }
  // Before plant step k, with the true state at t = k h.
  void step(std::int64_t k, const ClosedLoopState& x) {
    if (ideal_) return;
    sensor_.step(k, x.eta());
    held_ = PositionMeasurement::of(sensor_.measurement());
  }
  const PositionMeasurement& held() const { return held_; }
  Vec4 position(const ClosedLoopState& x) const { return ideal_ ? Vec4(x.eta()) : held_.eta; }
  // For LogRow::measured: the reading, or null with the ideal sensor.
  const Vec4* logged() const { return ideal_ ? nullptr : &held_.eta; }

 private:
  bool ideal_;
  PositionSensor sensor_;
  PositionMeasurement held_;
};

// The paper's: the controller is part of the ODE, evaluated in every RK4 stage. With a
// Known<...> Config (compiled_configuration.hpp) the loop satisfies and the ideal sensor, the
// right-hand side's body compiled for it.
template <class Config>
class ContinuousController {
 public:
  ContinuousController(const ClosedLoop& loop, const Measurement& measurement)
      : loop_(loop), measurement_(measurement) {}
  void sample(std::int64_t, double, ClosedLoopState&) {}
  [[gnu::always_inline]] void rhs(const TimeSignals& signals, const ClosedLoopState& x,
                                  ClosedLoopState& dx, ClosedLoopOutputs& out) const {
    if (Config::kKnown || measurement_.ideal()) {
      loop_.derivative_inline<Config>(signals, x, dx, out);
    } else {
      loop_.derivative(signals, x, measurement_.held(), dx, out);
    }
  }
  void final_outputs(const TimeSignals& signals, const ClosedLoopState& x,
                     ClosedLoopOutputs& out) const {
    ClosedLoopState dx;
    rhs(signals, x, dx, out);
  }

 private:
  const ClosedLoop& loop_;
  const Measurement& measurement_;
};

// The kernel of sampled_controller.hpp, updated every `every` steps on the position measured at
// that instant; between samples its command is held (zero-order hold) and only the plant moves.
class ZeroOrderHoldKernel {
 public:
  ZeroOrderHoldKernel(const ClosedLoop& loop, const Measurement& measurement,
                      const InitialConditions& initial, double step)
      : loop_(loop),
        measurement_(measurement),
        every_(loop.parameters().sampling.period_steps(step)),
        kernel_(sampled_controller_parameters(loop.parameters(), step)) {
    kernel_.reset(initial.eta_hat, initial.nu_hat);
  }

  void sample(std::int64_t k, double t, ClosedLoopState& x) {
    if (k % every_ != 0) return;
    TimeSignals signals;
    loop_.time_signals(t, signals);
    const SampledControllerResult& r =
        kernel_.update(t, measurement_.position(x), signals.reference);
    x.controller() = kernel_.state().x;
    held_.tau = r.tau;
    held_.command = r.command;
    held_.sliding_variable = r.sliding_variable;
    held_.allocation_iterations = r.allocation_iterations;
    held_.allocation_converged = r.allocation_converged;
  }
  void rhs(const TimeSignals& signals, const ClosedLoopState& x, ClosedLoopState& dx,
           ClosedLoopOutputs& out) const {
    loop_.plant_derivative(signals, x, held_.command, dx);
    out = held_;
    out.reference = signals.reference.value;
  }
  void final_outputs(const TimeSignals& signals, const ClosedLoopState&,
                     ClosedLoopOutputs& out) const {
    out = held_;
    out.reference = signals.reference.value;
  }

 private:
  const ClosedLoop& loop_;
  const Measurement& measurement_;
  std::int64_t every_;
  SampledController kernel_;
  ClosedLoopOutputs held_;
};

template <class Controller>
SimulationResult run(const ClosedLoop& loop, Measurement& measurement, Controller& controller,
                     const InitialConditions& initial, const SimulationSettings& settings,
                     LogSink* sink) {
  const double h = settings.step;
  const std::int64_t n = settings.steps();
  const std::int64_t log_every = settings.log_every();
  const TimeGrid grid(h);

  SimulationResult result;
  MetricsAccumulator metrics(loop.thrusters(), settings.settling_time, settings.convergence_band,
                             settings.observer_convergence_band, settings.allocation_metrics);
  // The state at t_k and at t_k+1, alternating: the step writes the new state into the other
  // buffer, so the one at t_k stays for the metrics and the log without a copy.
  std::array<ClosedLoopState, 2> states;
  states[0] = loop.initial_state(initial);
  ClosedLoopState* x_k = &states[0];
  ClosedLoopState* x_next = &states[1];
  ClosedLoopState k1, k2, k3, k4, scratch;
  ClosedLoopOutputs outputs;        // at the start of the current step (stage 1)
  ClosedLoopOutputs stage_outputs;  // stages 2-4, discarded
  // The time signals at the step's three stage times; stages 2 and 3 share t + h/2.
  StageTimeSignals stage_signals(loop, h);
  int stage = 0;  // RK4 stage 0..3 of the current step
  // (Inlined once, in rk4_step's loop over the stages: no call, no prologue per stage.)
  const auto rhs = [&](double, const ClosedLoopState& state, ClosedLoopState& rate)
      __attribute__((always_inline)) {
    controller.rhs(stage_signals.of_stage(stage), state, rate,
                   stage == 0 ? outputs : stage_outputs);
    ++stage;
  };

  for (std::int64_t k = 0; k < n; ++k) {
    const double t = grid.time(k);
    ClosedLoopState& x = *x_k;
    measurement.step(k, x);
    controller.sample(k, t, x);
    stage_signals.advance_to(k);
    stage = 0;
    rk4_step(rhs, t, h, x, *x_next, k1, k2, k3, k4, scratch);
    metrics.add(t, x, outputs, h);
    if (sink != nullptr && k % log_every == 0) {
      sink->write({t, &x, &outputs, measurement.logged()});
    }

    const ClosedLoopState& next = *x_next;
    if (const int bad = first_fault(next, settings.divergence_limit); bad >= 0) {
      result.ok = false;
      result.fault = {grid.time(k + 1), bad, next.x[bad]};
      result.final_state = next;
      result.final_time = result.fault.time;
      result.metrics = metrics.finish(x, t);
      return result;
    }
    if (sink != nullptr && (k + 1) % kStopPollSteps == 0 && sink->stop_requested()) {
      result.ok = false;
      result.interrupted = true;
      result.final_state = next;
      result.final_time = grid.time(k + 1);
      result.metrics = metrics.finish(x, t);
      return result;
    }
    std::swap(x_k, x_next);
  }
  ClosedLoopState& x = *x_k;

  // The last instant: outputs at the final state, logged and counted (no step follows it).
  const double t_end = grid.time(n);
  measurement.step(n, x);
  controller.sample(n, t_end, x);
  TimeSignals end_signals;
  loop.time_signals(t_end, end_signals);
  controller.final_outputs(end_signals, x, outputs);
  metrics.add(t_end, x, outputs, 0.0);
  if (sink != nullptr && n % log_every == 0) {
    sink->write({t_end, &x, &outputs, measurement.logged()});
  }
  result.final_state = x;
  result.final_time = t_end;
  result.metrics = metrics.finish(x, t_end);
  return result;
}

template <class Config>
SimulationResult run_continuous(const ClosedLoop& loop, Measurement& measurement,
                                const InitialConditions& initial,
                                const SimulationSettings& settings, LogSink* sink) {
  ContinuousController<Config> controller(loop, measurement);
  return run(loop, measurement, controller, initial, settings, sink);
}

// The paper's three presets on its five thrusters (Table II; the observer's gamma2 adapts with
// the ASMO of ANTSMC only), each with its body compiled (compiled_configuration.hpp).
using PaperAntsmc = Known<LawForm::antsmc, 5, true, true>;
using PaperNtsmc = Known<LawForm::ntsmc, 5, false, false>;
using PaperSmc = Known<LawForm::smc, 5, false, false>;

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink, bool compiled) {
  Measurement measurement(loop, settings.step);
  if (loop.parameters().sampling.sampled()) {
    ZeroOrderHoldKernel controller(loop, measurement, initial, settings.step);
    return run(loop, measurement, controller, initial, settings, sink);
  }
  if (compiled && measurement.ideal()) {
    if (loop.satisfies<PaperAntsmc>()) {
      return run_continuous<PaperAntsmc>(loop, measurement, initial, settings, sink);
    }
    if (loop.satisfies<PaperNtsmc>()) {
      return run_continuous<PaperNtsmc>(loop, measurement, initial, settings, sink);
    }
    if (loop.satisfies<PaperSmc>()) {
      return run_continuous<PaperSmc>(loop, measurement, initial, settings, sink);
    }
  }
  return run_continuous<RunTime>(loop, measurement, initial, settings, sink);
}

}  // namespace

SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink) {
  return simulate(loop, initial, settings, sink, true);
}

namespace detail {
SimulationResult simulate_run_time_body(const ClosedLoop& loop, const InitialConditions& initial,
                                        const SimulationSettings& settings, LogSink* sink) {
  return simulate(loop, initial, settings, sink, false);
}
}  // namespace detail

}  // namespace rovsmc
