// Fixed-step simulation of the closed loop with RK4, streaming log rows to a sink and
// accumulating metrics on every step, with a continuous or a sampled-data controller.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/metrics.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/time_grid.hpp"

namespace rovsmc {

/// Time grid and numerical guards of a run. Defaults are Section IV's.
struct SimulationSettings {
  double duration = 50.0;          ///< [s], an integer multiple of `step`
  double step = 0.0002;            ///< RK4 step [s]
  double log_interval = 0.001;     ///< time between log rows [s], an integer multiple of `step`
  double settling_time = 10.0;     ///< metrics after this time count as steady state [s]
  double convergence_band = 0.01;  ///< |eta - eta_d| band for convergence time [m, rad]
  double observer_convergence_band = 1e-3;  ///< |eta - eta_hat| band [m, rad]
  double divergence_limit = 1e6;            ///< |state component| above this is a runaway
  /// Append the thruster commands f1_cmd..fN_cmd to the CSV (off: the paper's 42 columns).
  bool log_commands = false;
  /// Report the allocation metrics (metrics.hpp) for the pseudo-inverse too (wls: always).
  bool allocation_metrics = false;

  std::int64_t steps() const;      ///< duration / step
  std::int64_t log_every() const;  ///< log_interval / step
};

/// One logged instant: the state and the quantities computed from it.
struct LogRow {
  double t = 0.0;
  const ClosedLoopState* state = nullptr;
  const ClosedLoopOutputs* outputs = nullptr;
  /// The measured position the controller saw at t (the sensor's output); null with the
  /// ideal sensor, where it is the state's eta.
  const Vec4* measured = nullptr;
};

/// Receives log rows. Called outside the right-hand side, once per `log_interval`.
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write(const LogRow& row) = 0;
  /// Polled every kStopPollSteps steps; true stops the run at once, reported as
  /// SimulationResult::interrupted. For a flag set by a signal handler: keep it cheap.
  virtual bool stop_requested() const { return false; }
};

/// How often simulate() asks its sink whether to stop [steps] (0.2 s of simulated time at the
/// paper's step; milliseconds of wall time).
inline constexpr std::int64_t kStopPollSteps = 1024;

/// Where and why a run stopped early.
/// NumericalFault::state_index of a controller whose output was refused (a plugin's fault: its
/// value is the PluginFault, plugin_controller.hpp).
inline constexpr int kControllerOutputFault = kStateSize;

struct NumericalFault {
  double time = 0.0;     ///< [s]
  int state_index = -1;  ///< component of ClosedLoopState::x, see state_name()
  double value = 0.0;    ///< its value (non-finite or beyond divergence_limit)
};

/// "at t = T s: STATE = V (non-finite or beyond simulation.divergence_limit = L)", numbers as
/// format_double writes them: the one description of a fault, which the CLI, a study's runs.csv
/// and the Python module's SimulationDiverged each put after the controller's name.
std::string describe(const NumericalFault& fault, double divergence_limit);

struct SimulationResult {
  Metrics metrics;
  bool ok = true;            ///< ran to the end without a numerical fault
  bool interrupted = false;  ///< stopped at the sink's request (then !ok, `fault` unset)
  NumericalFault fault;      ///< set when !ok && !interrupted
  ClosedLoopState final_state;
  double final_time = 0.0;
  /// The body of the right-hand side the run took (compiled_configuration.hpp): the switches
  /// it was compiled for, or (compiled false) the general body with the loop's configuration.
  Configuration body;
};

/// Runs the closed loop from `initial` over the settings' time grid. `sink` may be null.
/// A numerical fault, or the sink's stop_requested(), stops the run and is reported in the
/// result (never thrown); the sink has then received every row up to that point.
///
/// With loop.parameters().sampling.sampled(), the controller is the sampled-data kernel
/// (sampled_controller.hpp), updated every round(1 / (rate_hz step)) steps on the position measured
/// then, its command held in between; otherwise it is continuous (the paper). Throws
/// std::invalid_argument, before the run, if the sampling makes an invalid kernel
/// configuration (a Scenario never does: it is checked when parsed).
SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, LogSink* sink = nullptr);

/// simulate() of a loop whose controller's law is a plugin or external (law_type
/// LawType::plugin, LawType::external) with `law` as that law (instead of the plugin's
/// library): the caller's own controller (Python's rovsmc.simulate(controller=callable)), reset
/// first and updated like a plugin. Throws std::invalid_argument for another law. (simulate()
/// without `law` throws it for an external law.)
SimulationResult simulate(const ClosedLoop& loop, const InitialConditions& initial,
                          const SimulationSettings& settings, ExternalLaw& law,
                          LogSink* sink = nullptr);

namespace detail {
/// simulate() with the right-hand side's general body (RunTime) for every configuration,
/// where simulate() runs each loop in the body compiled for its configuration()
/// (compiled_configuration.hpp): for the test that both give the same bits.
SimulationResult simulate_run_time_body(const ClosedLoop& loop, const InitialConditions& initial,
                                        const SimulationSettings& settings,
                                        LogSink* sink = nullptr);
}  // namespace detail

/// The time signals (reference, disturbance) at the three stage times of RK4 step k on the
/// grid t_k = grid_time(k, h): t_k, t_k + h/2 and t_k + h. simulate() takes them from here.
///
/// Every kAnchorEvery steps the phases are evaluated with std::sin and std::cos at the anchor
/// t_a; in between, a stage time is t_a + j h/2, and its phase is the anchor's advanced by the
/// rotation omega j h/2 (angle addition, SineSignal::advanced), from a table computed once.
/// Each value is then within a few ulp of the sine at that time, with no error carried from
/// step to step, for about 1/30 of the trigonometry. Stage 4 of step k and stage 1 of step
/// k + 1 get the same numbers. No allocation after construction.
class StageTimeSignals {
 public:
  static constexpr int kAnchorEvery = 32;  ///< steps between evaluations by std::sin/std::cos
  /// Which of at_step's three signals (start, middle, end) RK4 stage 0..3 takes.
  static constexpr std::array<int, 4> kSignalsOfStage = {0, 1, 1, 2};

  StageTimeSignals(const ClosedLoop& loop, double step);

  /// The signals at t_k, t_k + h/2 and t_k + h: the reference and the disturbance only
  /// (`time` and the ocean current are advance_to's).
  void at_step(std::int64_t k, TimeSignals& start, TimeSignals& middle, TimeSignals& end);

  /// at_step's three signals of step k, held here, with `time` set to RK4's stage times t_k,
  /// t_k + h/2 and t_k + h (t_k = grid_time(k, h)). After step k - 1, stage 4's signals of that
  /// step serve as stage 1's of step k (the same numbers, as at_step's test shows), so a loop
  /// over consecutive steps evaluates two instants per step instead of three.
  void advance_to(std::int64_t k);
  /// The signals of RK4 stage 0..3 of the step advance_to was last given.
  const TimeSignals& of_stage(int stage) const {
    return signals_[kSignalsOfStage[static_cast<std::size_t>(stage)]];
  }

 private:
  struct Phases {
    SinePhase reference;
    SinePhase disturbance;
  };
  [[gnu::always_inline]] void stage(const Phases& rotation, TimeSignals& signals) const;

  const ClosedLoop& loop_;
  TimeGrid grid_;
  std::array<Phases, 2 * kAnchorEvery + 1> rotations_;  // omega j h/2, j = 0 .. 2 kAnchorEvery
  std::int64_t anchor_step_ = -1;
  Phases anchor_;
  std::array<TimeSignals, 3> signals_;  // advance_to's start, middle and end
  std::int64_t step_ = -2;              // the step advance_to was last given
};

}  // namespace rovsmc
