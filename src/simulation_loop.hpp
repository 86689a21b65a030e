// The simulation loop of simulate() (simulation.cpp), private to the library: the RK4 loop over
// the time grid with the metrics, the log and the fault check, for a continuous controller
// (the paper's) or the sampled-data kernel. A template, so that each body of the right-hand
// side compiled for a configuration (compiled_configuration.hpp) gets its own loop, through one
// dispatch (run_compiled) from the loop's Configuration to its Compiled<...>: one translation
// unit per thruster bucket (simulation_bodies_4.cpp ... _12.cpp), since GCC's inlining budget is
// per translation unit and too many loops in one left some of the paper's inlined calls out of
// line (+140 instructions per step, docs/performance.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/composition_controller.hpp"
#include "rovsmc/metrics.hpp"
#include "rovsmc/packet.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/sensor.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc::detail {

// First component that is non-finite or beyond the limit, or -1. NaN fails `<`.
[[gnu::always_inline]] inline int first_fault(const ClosedLoopState& x, double limit) {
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
    // The sensor acts on the steps that take a sample (k = j P) or deliver one (k = j P + L)
    // only; on the others PositionSensor::step changes nothing, and is not called.
    if (ideal_ || k < next_event_) return;
    sensor_.step(k, x.eta());
    const SensorTiming& timing = sensor_.timing();
    const std::int64_t p = timing.period_steps;
    const std::int64_t l = timing.latency_steps;
    const std::int64_t next_sample = (k / p + 1) * p;
    const std::int64_t next_delivery = k < l ? l : ((k - l) / p + 1) * p + l;
    next_event_ = std::min(next_sample, next_delivery);
    // The reading changes with a delivery only: its heading's cosine and sine once per delivery.
    if (sensor_.delivered_sample() != held_sample_) {
      held_sample_ = sensor_.delivered_sample();
      held_ = PositionMeasurement::of(sensor_.measurement());
    }
  }
  const PositionMeasurement& held() const { return held_; }
  Vec4 position(const ClosedLoopState& x) const { return ideal_ ? Vec4(x.eta()) : held_.eta; }
  // For LogRow::measured: the reading, or null with the ideal sensor.
  const Vec4* logged() const { return ideal_ ? nullptr : &held_.eta; }

 private:
  bool ideal_;
  PositionSensor sensor_;
  PositionMeasurement held_;
  std::int64_t held_sample_ = -2;  // the sample held_ holds (-1: none delivered yet)
  std::int64_t next_event_ = 0;    // the next step that samples or delivers
};

// The paper's: the controller is part of the ODE, evaluated in every RK4 stage. With a
// Compiled<...> Config (compiled_configuration.hpp) of the loop's configuration(), the
// right-hand side's body compiled for it.
template <class Config>
class ContinuousController {
 public:
  ContinuousController(const ClosedLoop& loop, const Measurement& measurement)
      : loop_(loop), measurement_(measurement) {}
  /// The body this controller runs (SimulationResult::body): Config's switches.
  Configuration body() const {
    Configuration c = loop_.configuration();
    c.compiled = Config::kKnown;
    if constexpr (Config::kKnown) {
      c.sampled = false;
      c.form = Config::kForm;
      c.allocation = Config::kAllocation;
      c.thruster_bucket = Config::kThrusters;
      c.sensor = Config::kSensor;
    }
    return c;
  }
  void sample(std::int64_t, double, ClosedLoopState&) {}
  [[gnu::always_inline]] void rhs(const TimeSignals& signals, const ClosedLoopState& x,
                                  ClosedLoopState& dx, ClosedLoopOutputs& out) const {
    if constexpr (!Config::kKnown) {
      if (measurement_.ideal()) {
        loop_.derivative_inline(signals, x, dx, out);
      } else {
        loop_.derivative(signals, x, measurement_.held(), dx, out);
      }
    } else if constexpr (Config::kSensor) {
      loop_.derivative_inline<Config>(signals, x, measurement_.held(), dx, out);
    } else {
      loop_.derivative_inline<Config>(signals, x, dx, out);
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

// A discrete controller's update `r` (SampledControllerResult, CompositionOutput) as the outputs
// held until its next update, and those outputs at an instant of the plant's.
template <class Update>
void hold(const Update& r, ClosedLoopOutputs& held) {
  held.tau = r.tau;
  held.command = r.command;
  held.sliding_variable = r.sliding_variable;
  held.allocation_iterations = r.allocation_iterations;
  held.allocation_converged = r.allocation_converged;
}
inline void held_outputs(const ClosedLoopOutputs& held, const TimeSignals& signals,
                         ClosedLoopOutputs& out) {
  out = held;
  out.reference = signals.reference.value;
}

// The kernel of sampled_controller.hpp, updated every `every` steps on the position measured at
// that instant; between samples its command is held (zero-order hold) and only the plant moves,
// with the thrusters of the bucket `Bucket` (0: read at run time).
template <int Bucket>
class ZeroOrderHoldKernel {
  struct Plant {  // the plant's one switch, its thruster bucket
    static constexpr int kThrusters = Bucket;
  };

 public:
  ZeroOrderHoldKernel(const ClosedLoop& loop, const Measurement& measurement,
                      const InitialConditions& initial, double step)
      : loop_(loop),
        measurement_(measurement),
        every_(loop.parameters().sampling.period_steps(step)),
        kernel_(sampled_controller_parameters(loop.parameters(), step)) {
    kernel_.reset(initial.eta_hat, initial.nu_hat);
  }
  Configuration body() const {
    Configuration c = loop_.configuration();
    c.compiled = Bucket > 0;
    if (Bucket > 0) c.thruster_bucket = Bucket;
    return c;
  }

  void sample(std::int64_t k, double t, ClosedLoopState& x) {
    if (k % every_ != 0) return;
    TimeSignals signals;
    loop_.time_signals(t, signals);
    const SampledControllerResult& r =
        kernel_.update(t, measurement_.position(x), signals.reference);
    x.controller() = kernel_.state().x;
    hold(r, held_);
  }
  [[gnu::always_inline]] void rhs(const TimeSignals& signals, const ClosedLoopState& x,
                                  ClosedLoopState& dx, ClosedLoopOutputs& out) const {
    if constexpr (Bucket > 0) {
      loop_.plant_derivative_inline<Plant>(signals, x, held_.command, dx);
    } else {
      loop_.plant_derivative(signals, x, held_.command, dx);
    }
    held_outputs(held_, signals, out);
  }
  void final_outputs(const TimeSignals& signals, const ClosedLoopState&,
                     ClosedLoopOutputs& out) const {
    held_outputs(held_, signals, out);
  }

 private:
  const ClosedLoop& loop_;
  const Measurement& measurement_;
  std::int64_t every_;
  SampledController kernel_;
  ClosedLoopOutputs held_;
};

// A composition other than the paper's (composition_controller.hpp): updated at the instants
// of its UpdateClock on the position measured then, its command held in between; the plant
// moves, and with it the paper's observer when it is the estimator (driven by the held
// measurement and command, as in the continuous loop) and the tsm law's K (eq. 40, with the
// held s). The other estimators' estimates are written into the state's eta_hat and nu_hat at
// each update (their rates zero), so that the metrics and the log see them.
// A plugin law with law.update continuous is no update: evaluated in every RK4 stage from the
// stage's state (the paper's loop: its command drives the plant and the paper's observer in the
// same right-hand side), on sliding_mode's or ideal's estimates.
class CompositionPolicy {
 public:
  // `external`: the law of a plugin controller given by the caller (simulate with an
  // ExternalLaw), instead of its library; reset here, and must outlive the run.
  CompositionPolicy(const ClosedLoop& loop, const Measurement& measurement,
                    const InitialConditions& initial, double step, ExternalLaw* external = nullptr)
      : loop_(loop),
        measurement_(measurement),
        clock_(controller_period(loop.parameters(), step), step),
        h_(step),
        controller_(loop.controller(), loop.nominal_model(),
                    static_cast<double>(clock_.steps_lo()) * step,
                    static_cast<double>(clock_.steps_hi()) * step),
        sliding_mode_(loop.parameters().controller.estimator == EstimatorType::sliding_mode),
        tsm_(loop.parameters().controller.law_type == LawType::tsm),
        pid_(loop.parameters().controller.law_type == LawType::pid),
        continuous_(loop.parameters().controller.law_type == LawType::plugin &&
                    loop.parameters().controller.plugin.update == PluginUpdate::continuous) {
    const ControllerParameters& p = loop.parameters().controller;
    if (continuous_ && !sliding_mode_ && p.estimator != EstimatorType::ideal) {
      throw std::invalid_argument(
          std::string("a continuous plugin law runs on an estimator integrated with the plant "
                      "(sliding_mode or ideal), not ") +
          name(p.estimator));
    }
    if (continuous_ && external != nullptr && !external->continuous()) {
      throw std::invalid_argument(
          "law.update continuous: the external law has no evaluate (it runs sampled only)");
    }
    if (external_law(p.law_type) && external != nullptr) {
      external->reset();
      controller_.set_plugin(external);
    } else if (p.law_type == LawType::plugin) {
      // Loaded (dlopen, create) once per run. The scenario's reader has loaded it once already
      // (a broken plugin is a bad input there); one that fails now (the file replaced since)
      // leaves no library: its first update is the fault update_failed.
      try {
        plugin_.emplace(
            PluginController::load(p.plugin.library, p.plugin.parameters,
                                   plugin_vehicle(loop.nominal_model(), loop.thrusters().count()),
                                   controller_period(loop.parameters(), step), p.plugin.update));
        controller_.set_plugin(&*plugin_);
      } catch (const PluginError&) {
        plugin_.reset();
      }
    }
    controller_.reset(initial.eta_hat, initial.nu_hat);
  }
  // A plugin's fault at the last update: the run's numerical fault (its state_index
  // kControllerOutputFault, its value the PluginFault), set when failed().
  bool failed() const { return fault_.state_index >= 0; }
  const NumericalFault& fault() const { return fault_; }
  Configuration body() const {
    Configuration c = loop_.configuration();
    c.compiled = false;
    return c;
  }

  void sample(std::int64_t k, double t, ClosedLoopState& x) {
    if (continuous_) {
      // ideal's estimates at t_k for the log (held over the step, their rates zero).
      if (!sliding_mode_) {
        x.eta_hat() = measurement_.position(x);
        x.nu_hat() = x.nu();
      }
      return;
    }
    if (!clock_.due(k)) return;
    TimeSignals signals;
    loop_.time_signals(t, signals);
    CompositionInputs in;
    in.t = t;
    in.dt = static_cast<double>(k - last_update_) * h_;
    if (last_update_ < 0) in.dt = static_cast<double>(clock_.steps_lo()) * h_;
    last_update_ = k;
    in.measured = measurement_.ideal() ? PositionMeasurement::of(x.eta()) : measurement_.held();
    in.reference = signals.reference;
    in.true_nu = x.nu();
    in.observer_eta_hat = x.eta_hat();
    in.observer_nu_hat = x.nu_hat();
    in.switching_gain = x.switching_gain();
    // pid's IMU vertical acceleration: the plant's w_dot under the command held until now
    // (with roll and pitch zero, the earth-z acceleration). The other laws read none, and a
    // law updated every plant step would pay a plant derivative per step for it.
    if (pid_) {
      ClosedLoopState dx;
      loop_.plant_derivative(signals, x, held_.command, dx);
      in.acceleration_z = dx.nu()[2];
    }
    const CompositionOutput& r = controller_.update(in);
    if (r.plugin_fault != PluginFault::none) [[unlikely]] {
      fault_ = {t, kControllerOutputFault, static_cast<double>(r.plugin_fault)};
    }
    if (!sliding_mode_) {
      x.eta_hat() = r.eta_hat;
      x.nu_hat() = r.nu_hat;
    }
    hold(r, held_);
  }
  [[gnu::always_inline]] void rhs(const TimeSignals& signals, const ClosedLoopState& x,
                                  ClosedLoopState& dx, ClosedLoopOutputs& out) const {
    if (continuous_) {
      continuous_rhs(signals, x, dx, out);
      return;
    }
    loop_.plant_derivative(signals, x, held_.command, dx);  // (its controller rates zero)
    if (sliding_mode_) {
      const PositionMeasurement measured =
          measurement_.ideal() ? PositionMeasurement::of(x.eta()) : measurement_.held();
      const OutputFeedbackLaw& c = loop_.controller();
      c.derivative(x, c.inputs(measured, held_.command, held_.sliding_variable), dx);
      if (!tsm_) dx.switching_gain().setZero();
    } else if (tsm_) {
      dx.switching_gain() = loop_.parameters().controller.law.gain.derivative(
          x.switching_gain(), held_.sliding_variable);
    }
    held_outputs(held_, signals, out);
  }
  void final_outputs(const TimeSignals& signals, const ClosedLoopState& x,
                     ClosedLoopOutputs& out) const {
    if (continuous_) {
      ClosedLoopState dx;
      continuous_rhs(signals, x, dx, out);
      return;
    }
    held_outputs(held_, signals, out);
  }

 private:
  // A continuous plugin law at the stage's state: as ClosedLoop::derivative for the paper's law,
  // its command driving the plant and the observer (sliding_mode). A fault (the first) is the
  // run's, found by the loop after the step; its stage runs on zero commands.
  void continuous_rhs(const TimeSignals& signals, const ClosedLoopState& x, ClosedLoopState& dx,
                      ClosedLoopOutputs& out) const {
    const PositionMeasurement measured =
        measurement_.ideal() ? PositionMeasurement::of(x.eta()) : measurement_.held();
    ExternalLawInputs in;
    in.t = signals.time;
    in.eta = measured.eta;
    in.cos_psi = measured.cos_psi;
    in.sin_psi = measured.sin_psi;
    in.eta_hat = sliding_mode_ ? Vec4(x.eta_hat()) : measured.eta;
    in.nu_hat = sliding_mode_ ? Vec4(x.nu_hat()) : Vec4(x.nu());
    in.reference = signals.reference;
    const PluginFault f = controller_.evaluate_plugin(in, out);
    if (f != PluginFault::none && !failed()) [[unlikely]] {
      fault_ = {signals.time, kControllerOutputFault, static_cast<double>(f)};
    }
    out.sliding_variable.setZero();
    out.reference = signals.reference.value;
    loop_.plant_derivative(signals, x, out.command, dx);
    if (sliding_mode_) {
      const OutputFeedbackLaw& c = loop_.controller();
      c.derivative(x, c.inputs(measured, out.command, out.sliding_variable), dx);
    }
    dx.switching_gain().setZero();
  }

  const ClosedLoop& loop_;
  const Measurement& measurement_;
  UpdateClock clock_;
  double h_;
  CompositionController controller_;
  bool sliding_mode_;
  bool tsm_;
  bool pid_;
  bool continuous_;
  std::int64_t last_update_ = -1;
  ClosedLoopOutputs held_;
  std::optional<PluginController> plugin_;
  mutable NumericalFault fault_;  // a continuous law's stage sets it (rhs is const)
};

template <class Controller>
SimulationResult simulation_loop(const ClosedLoop& loop, Measurement& measurement,
                                 Controller& controller, const InitialConditions& initial,
                                 const SimulationSettings& settings, LogSink* sink) {
  const double h = settings.step;
  const std::int64_t n = settings.steps();
  const std::int64_t log_every = settings.log_every();
  const TimeGrid grid(h);

  SimulationResult result;
  result.body = controller.body();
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

  // A plugin's output refused, at an update or (continuous) in a stage of the step from x at t.
  const auto controller_failed = [&](const ClosedLoopState& x, double t) {
    if constexpr (requires { controller.failed(); }) {
      if (controller.failed()) [[unlikely]] {
        result.ok = false;
        result.fault = controller.fault();
        result.final_state = x;
        result.final_time = t;
        result.metrics = metrics.finish(x, t);
        return true;
      }
    }
    return false;
  };

  for (std::int64_t k = 0; k < n; ++k) {
    const double t = grid.time(k);
    ClosedLoopState& x = *x_k;
    measurement.step(k, x);
    controller.sample(k, t, x);
    if (controller_failed(x, t)) return result;
    stage_signals.advance_to(k);
    stage = 0;
    rk4_step(rhs, t, h, x, *x_next, k1, k2, k3, k4, scratch);
    if (controller_failed(x, t)) return result;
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
  return simulation_loop(loop, measurement, controller, initial, settings, sink);
}

/// The run of `loop` in the body compiled for its configuration() (which has the thruster
/// bucket `Bucket` and is compiled()), into `result`; false when no body covers it.
/// Instantiated once per bucket, each in its own translation unit (simulation_bodies_N.cpp),
/// and nowhere else (extern below).
template <int Bucket>
bool run_compiled(const ClosedLoop& loop, Measurement& measurement,
                  const InitialConditions& initial, const SimulationSettings& settings,
                  LogSink* sink, SimulationResult& result) {
  const Configuration& c = loop.configuration();
  if (!c.compiled || c.thruster_bucket != Bucket) return false;
  if (c.sampled) {
    ZeroOrderHoldKernel<Bucket> controller(loop, measurement, initial, settings.step);
    result = simulation_loop(loop, measurement, controller, initial, settings, sink);
    return true;
  }
  using enum AllocationMethod;
  return with_constant<LawForm::antsmc, LawForm::ntsmc, LawForm::smc>(c.form, [&]<LawForm Form>() {
    with_constant<pseudoinverse, wls>(c.allocation, [&]<AllocationMethod Allocation>() {
      with_constant<false, true>(c.sensor, [&]<bool Sensor>() {
        result = run_continuous<Compiled<Form, Allocation, Bucket, Sensor>>(
            loop, measurement, initial, settings, sink);
      });
    });
  });
}

#define ROVSMC_BODIES_OF_BUCKET(EXTERN, BUCKET)                                                  \
  EXTERN template bool run_compiled<BUCKET>(const ClosedLoop&, Measurement&,                     \
                                            const InitialConditions&, const SimulationSettings&, \
                                            LogSink*, SimulationResult&);
ROVSMC_BODIES_OF_BUCKET(extern, 4)
ROVSMC_BODIES_OF_BUCKET(extern, 5)
ROVSMC_BODIES_OF_BUCKET(extern, 6)
ROVSMC_BODIES_OF_BUCKET(extern, 8)
ROVSMC_BODIES_OF_BUCKET(extern, 12)

}  // namespace rovsmc::detail
