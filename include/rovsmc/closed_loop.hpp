// The whole output-feedback closed loop of Section IV as one ODE: plant (eta, nu), thruster
// forces f, observer (eta_hat, nu_hat, z, gamma2) and the switching gain K. The controller and
// the allocation (one OutputFeedbackLaw, output_feedback.hpp) are evaluated inside every call
// (a continuous-time controller). For a sampled-data controller the plant alone is integrated
// here (plant_derivative) and the controller is the kernel of sampled_controller.hpp.
//
//   plant:      eta_dot = J nu,  M nu_dot = B f + J^T d(t) - C(nu) nu - D(nu) nu - g
//               (with an ocean current, current.hpp: in nu_r = nu - nu_c, see
//               VehicleModel::acceleration_in_current and docs/model.md)
//   thrusters:  f_dot = (f_cmd - f) / T_thr,   f_cmd = clamp(B+ tau)   (N thrusters, thrusters.hpp)
//   observer:   see observer.hpp, driven by the measured eta and tau_obs = B f_cmd
//   law:        see control_law.hpp, tau from eta_hat, nu_hat and eta_d
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/control_law.hpp"
#include "rovsmc/current.hpp"
#include "rovsmc/integrator.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/output_feedback.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/sensor.hpp"
#include "rovsmc/signals.hpp"
#include "rovsmc/state_arithmetic.hpp"
#include "rovsmc/thrusters.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Number of states of the closed loop: 4 + 4 + kMaxThrusters + 4 + 4 + 4 + 4 + 4 (the thrust
/// block has room for every layout; entries past Thrusters::count() stay zero).
inline constexpr int kStateSize = 8 + kMaxThrusters + kControllerStateSize;

/// The closed loop's state as one vector, with named views. Plain value: copy, store, replay.
struct ClosedLoopState {
  using Vector = Eigen::Matrix<double, kStateSize, 1>;
  // Offsets of each block in `x`.
  static constexpr int kEta = 0, kNu = 4, kThrust = 8, kEtaHat = kThrust + kMaxThrusters,
                       kNuHat = kEtaHat + 4, kFilter = kEtaHat + 8, kGamma2 = kEtaHat + 12,
                       kGain = kEtaHat + 16;

  Vector x = Vector::Zero();

  /// Evaluates a lazy combination of states (state_arithmetic.hpp) in one pass.
  template <class Expression>
  ClosedLoopState& operator=(const StateExpression<Expression>& e) {
    detail::assign_by_packets(x, e.vector);
    return *this;
  }

  auto eta() { return x.segment<4>(kEta); }  ///< earth-fixed position [m, rad]
  auto eta() const { return x.segment<4>(kEta); }
  auto nu() { return x.segment<4>(kNu); }  ///< body-fixed velocity [m/s, rad/s]
  auto nu() const { return x.segment<4>(kNu); }
  /// Actual thruster forces f [N]; entries past Thrusters::count() are zero.
  auto thrust() { return x.segment<kMaxThrusters>(kThrust); }
  auto thrust() const { return x.segment<kMaxThrusters>(kThrust); }
  auto eta_hat() { return x.segment<4>(kEtaHat); }
  auto eta_hat() const { return x.segment<4>(kEtaHat); }
  auto nu_hat() { return x.segment<4>(kNuHat); }
  auto nu_hat() const { return x.segment<4>(kNuHat); }
  auto filter() { return x.segment<4>(kFilter); }  ///< z, the equivalent injection [m/s]
  auto filter() const { return x.segment<4>(kFilter); }
  auto gamma2() { return x.segment<4>(kGamma2); }  ///< observer gain in use
  auto gamma2() const { return x.segment<4>(kGamma2); }
  auto switching_gain() { return x.segment<4>(kGain); }  ///< K in use
  auto switching_gain() const { return x.segment<4>(kGain); }
  /// eta_hat, nu_hat, z, gamma2 and K: the controller's 20 states, contiguous.
  auto controller() { return x.segment<kControllerStateSize>(kEtaHat); }
  auto controller() const { return x.segment<kControllerStateSize>(kEtaHat); }
};

template <>
inline constexpr bool is_state<ClosedLoopState> = true;

/// Human-readable name of state component i ("eta.x", "nu_hat.r", "thrust.u3", ...; the
/// thrust block is named u1..u12 whatever the layout's count).
const char* state_name(int i);

/// How the controller runs in a simulation: continuous, as in the paper, or sampled-data.
struct ControllerSampling {
  /// 0: continuous (evaluated in every RK4 stage); > 0: the kernel of sampled_controller.hpp runs
  /// at this rate, its command held between samples [Hz]. 1 / rate_hz must be an integer multiple
  /// of the simulation step.
  double rate_hz = 0.0;
  /// Sub-steps of the kernel per control period; 0: period / simulation step (the observer
  /// integrated at the plant's step), made even for Euler (see resolved_substeps).
  int substeps = 0;
  /// The kernel's sub-step method (integrator.hpp).
  Integrator integrator = Integrator::rk4;

  bool sampled() const { return rate_hz > 0.0; }
  /// Plant steps of `step` per control period: round(1 / (rate_hz step)), at least 1.
  std::int64_t period_steps(double step) const {
    return std::max<std::int64_t>(1, std::llround(1.0 / (rate_hz * step)));
  }
  /// The kernel's sub-steps per period: `substeps`, or period_steps(step) when it is 0, plus
  /// one if that is odd and the integrator is Euler (an odd number of Euler sub-steps ends
  /// alternate periods on opposite sides of the observer's two-step chattering cycle, and
  /// ANTSMC's tau then jumps every period; docs/kernel.md).
  int resolved_substeps(double step) const {
    if (substeps > 0) return substeps;
    const int n = static_cast<int>(period_steps(step));
    return integrator == Integrator::euler && n % 2 == 1 ? n + 1 : n;
  }
};

/// Everything that defines one closed-loop simulation except its time grid. The defaults are
/// Section IV's, with the ANTSMC controller.
struct ClosedLoopParameters {
  VehicleParameters plant;  ///< the true vehicle (Table I)
  /// The observer/controller model is nominal_scale x plant (Section IV: 0.8) unless
  /// nominal_vehicle is given; see nominal_parameters().
  double nominal_scale = 0.8;
  /// The observer/controller model itself, in absolute values; when given, nominal_scale is
  /// not used. For a model error that differs per parameter.
  std::optional<VehicleParameters> nominal_vehicle;
  ThrusterParameters thrusters;
  /// eta_d(t) [m, rad]; Section IV: 0.1 sin(0.1 pi t).
  SineParameters reference = uniform_sine(0.1, 0.05);
  /// d(t), earth-fixed [N, N m]; Section IV: 0.1 sin(0.2 pi t).
  SineParameters disturbance = uniform_sine(0.1, 0.1);
  ControllerParameters controller = antsmc_preset();
  /// The measured position (sensor.hpp) that simulate() gives the controller; ideal by default.
  SensorParameters sensor;
  ControllerSampling sampling;  ///< continuous by default (the paper)
  /// The ocean current the plant moves in (current.hpp); none by default (the paper).
  CurrentParameters current;
};

/// The parameters of the nominal model the observer and the controller use: nominal_vehicle
/// if given, else nominal_scale x plant.
VehicleParameters nominal_parameters(const ClosedLoopParameters& parameters);

/// The update period of a controller other than the paper's composition (composition.hpp) on
/// a plant grid of `step`: pid's law period (ArduSub's 1/400 s), else 1 / rate_hz when it is
/// sampled, else one plant step [s].
double controller_period(const ClosedLoopParameters& parameters, double step);

/// Initial values (Section IV: eta = -0.2, nu = 0, eta_hat = 0, nu_hat = -0.2).
struct InitialConditions {
  Vec4 eta = Vec4::Constant(-0.2);
  Vec4 nu = Vec4::Zero();
  Vec4 eta_hat = Vec4::Zero();
  Vec4 nu_hat = Vec4::Constant(-0.2);
};

/// Quantities computed while evaluating the right-hand side, for logging and metrics.
struct ClosedLoopOutputs {
  Vec4 reference = Vec4::Zero();                ///< eta_d
  Vec4 tau = Vec4::Zero();                      ///< controller output before allocation
  ThrustVector command = ThrustVector::Zero();  ///< f_cmd = allocation(tau)
  Vec4 sliding_variable = Vec4::Zero();         ///< s
  int allocation_iterations = 0;                ///< wls active-set iterations (else 0)
  bool allocation_converged = true;             ///< false: wls stopped at max_iterations
};

/// The loop's inputs that depend on time alone: eta_d with its derivatives, and the
/// earth-fixed disturbance d. RK4 stages at the same t (stages 2 and 3, at t + h/2) share them.
struct TimeSignals {
  double time = 0.0;                ///< t [s] (the open-loop controller's start)
  SignalSample reference;           ///< eta_d, eta_d_dot, eta_d_ddot [m, rad, /s, /s^2]
  Vec4 disturbance = Vec4::Zero();  ///< d(t), earth-fixed [N, N m]
  /// V_c(t) and dV_c/dt, earth-fixed [m/s, m/s^2]; zero (and not read) without a current.
  CurrentSample current;
};

/// The closed loop's right-hand side. Immutable after construction; thread-safe to share.
class ClosedLoop {
 public:
  explicit ClosedLoop(const ClosedLoopParameters& parameters = {});

  const ClosedLoopParameters& parameters() const { return parameters_; }
  const VehicleModel& plant() const { return plant_; }
  const VehicleModel& nominal_model() const { return nominal_; }
  const Thrusters& thrusters() const { return thrusters_; }
  const Observer& observer() const { return controller_.observer(); }
  const ControlLaw& control_law() const { return controller_.control_law(); }
  /// The controller the loop evaluates: observer, law, gain law and allocation.
  const OutputFeedbackLaw& controller() const { return controller_; }
  const SineSignal& reference() const { return reference_; }
  const SineSignal& disturbance() const { return disturbance_; }
  /// The ocean current (current.hpp); has_current() false: none, the paper's plant exactly.
  const OceanCurrent& current() const { return current_; }
  bool has_current() const { return has_current_; }

  /// State at t = 0: thrust and filter zero, gains at their laws' initial values.
  ClosedLoopState initial_state(const InitialConditions& initial = {}) const;

  /// dx/dt at (t, x). Real-time safe: no allocation, no exceptions.
  void derivative(double t, const ClosedLoopState& x, ClosedLoopState& dx,
                  ClosedLoopOutputs& outputs) const;

  /// The reference, the disturbance and the current at t.
  void time_signals(double t, TimeSignals& signals) const;
  /// The same from the phases of the two signals at one instant (SineSignal::phase):
  /// time_signals(reference().phase(t), disturbance().phase(t), s) is time_signals(t, s) but for
  /// the current, which the caller sets from current().at(t) when has_current().
  void time_signals(const SinePhase& reference, const SinePhase& disturbance,
                    TimeSignals& signals) const {
    signals.reference = reference_.sample(reference);
    signals.disturbance = disturbance_.value(disturbance);
  }
  /// dx/dt at x with the time signals of its instant given, time_signals(t, signals): the same
  /// numbers as derivative(t, x, dx, outputs), bit for bit.
  void derivative(const TimeSignals& signals, const ClosedLoopState& x, ClosedLoopState& dx,
                  ClosedLoopOutputs& outputs) const;
  /// The same function, defined in this header so that a loop inlines it (simulate() does:
  /// no call, prologue and register spills four times per RK4 step). With a Compiled<...>
  /// `Config` (compiled_configuration.hpp) of configuration(), the body compiled for it: the
  /// same numbers, bit for bit.
  template <class Config = RunTime>
  [[gnu::always_inline]] void derivative_inline(const TimeSignals& signals,
                                                const ClosedLoopState& x, ClosedLoopState& dx,
                                                ClosedLoopOutputs& outputs) const;
  /// The same with the position the controller sees given (below), inline.
  template <class Config = RunTime>
  [[gnu::always_inline]] void derivative_inline(const TimeSignals& signals,
                                                const ClosedLoopState& x,
                                                const PositionMeasurement& measured,
                                                ClosedLoopState& dx,
                                                ClosedLoopOutputs& outputs) const;
  /// The switches of this loop's configuration (compiled_configuration.hpp), computed once at
  /// construction: the body simulate() runs it in.
  const Configuration& configuration() const { return configuration_; }
  /// The same with the position the controller sees given: `measured` instead of the true
  /// eta (the sensor hook; the overloads above pass the true eta exactly). The plant keeps
  /// the true heading; the observer and the law use the measured one.
  void derivative(const TimeSignals& signals, const ClosedLoopState& x,
                  const PositionMeasurement& measured, ClosedLoopState& dx,
                  ClosedLoopOutputs& outputs) const;

  /// The plant alone, eta, nu and f, driven by a held thruster command `command` (a
  /// sampled-data controller): the controller's 20 rates are zero, its states constant between
  /// samples. The same plant equations as derivative(), bit for bit.
  void plant_derivative(const TimeSignals& signals, const ClosedLoopState& x,
                        const ThrustVector& command, ClosedLoopState& dx) const;
  /// The same, inline, with the thruster bucket of `Config` (compiled_configuration.hpp).
  template <class Config = RunTime>
  [[gnu::always_inline]] void plant_derivative_inline(const TimeSignals& signals,
                                                      const ClosedLoopState& x,
                                                      const ThrustVector& command,
                                                      ClosedLoopState& dx) const {
    const CosSin j = heading_cos_sin(x.eta()[3]);
    plant_derivative<Config>(signals, x, j.cos, j.sin, command, dx);
    dx.controller().setZero();
  }

 private:
  ClosedLoopParameters parameters_;
  VehicleModel plant_;
  VehicleModel nominal_;
  Thrusters thrusters_;
  OutputFeedbackLaw controller_;
  SineSignal reference_;
  SineSignal disturbance_;
  OceanCurrent current_;
  bool has_current_ = false;  // decided once: the plant's body with or without the current
  Configuration configuration_;
  // plant_derivative's body with the current (out of line: not on the paper's path).
  void plant_derivative_in_current(const TimeSignals& signals, const ClosedLoopState& x, double c,
                                   double s, const ThrustVector& command,
                                   ClosedLoopState& dx) const;
  template <class Config = RunTime>
  [[gnu::always_inline]] void derivative(const TimeSignals& signals, const ClosedLoopState& x,
                                         double cos_psi, double sin_psi,
                                         const PositionMeasurement& measured, ClosedLoopState& dx,
                                         ClosedLoopOutputs& outputs) const;
  template <class Config = RunTime>
  [[gnu::always_inline]] void plant_derivative(const TimeSignals& signals, const ClosedLoopState& x,
                                               double cos_psi, double sin_psi,
                                               const ThrustVector& command,
                                               ClosedLoopState& dx) const;
};

// The bodies every right-hand side runs, inlined into each overload (closed_loop.cpp) and, through
// derivative_inline, into the simulation loop.
template <class Config>
inline void ClosedLoop::plant_derivative(const TimeSignals& signals, const ClosedLoopState& x,
                                         double c, double s, const ThrustVector& command,
                                         ClosedLoopState& dx) const {
  if (has_current_) [[unlikely]] {
    plant_derivative_in_current(signals, x, c, s, command, dx);
    return;
  }
  // Body frame, with the earth-fixed disturbance rotated in by the true heading.
  const Vec4 nu = x.nu();
  const Vec4 thrust_force = thrusters_.body_force<Config::kThrusters>(x.thrust());
  const Vec4 disturbance = rotate_transposed(c, s, signals.disturbance);
  dx.eta() = rotate(c, s, nu);
  dx.nu() = plant_.acceleration(nu, thrust_force + disturbance);
  thrusters_.lag_derivative<Config::kThrusters>(x.thrust(), command, dx.thrust());
}

template <class Config>
inline void ClosedLoop::derivative(const TimeSignals& signals, const ClosedLoopState& x, double c,
                                   double s, const PositionMeasurement& measured,
                                   ClosedLoopState& dx, ClosedLoopOutputs& out) const {
  // Controller: eta_hat, nu_hat, the measured heading and the reference give tau, s and f_cmd,
  // read from x and written to `out` in place.
  // The law's C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0 and J(psi) nu_hat serve the observer
  // too (the same heading: the measured one).
  ObserverTerms terms;
  controller_.output<Config>(signals.time, x, measured.cos_psi, measured.sin_psi, signals.reference,
                             out, &terms);
  out.reference = signals.reference.value;

  // Plant, driven by the command just computed.
  plant_derivative<Config>(signals, x, c, s, out.command, dx);

  // Observer (driven by the measured position and the force it believes is applied) and K.
  ControllerInputs inputs = controller_.inputs<Config>(measured, out.command, out.sliding_variable);
  inputs.observer_terms = &terms;
  controller_.derivative<Config>(x, inputs, dx);
}

template <class Config>
inline void ClosedLoop::derivative_inline(const TimeSignals& signals, const ClosedLoopState& x,
                                          ClosedLoopState& dx, ClosedLoopOutputs& out) const {
  // The paper: the observer and the controller see the true position, exactly, so the
  // measured heading's cosine and sine are the plant's.
  const CosSin j = heading_cos_sin(x.eta()[3]);
  derivative<Config>(signals, x, j.cos, j.sin, PositionMeasurement{x.eta(), j.cos, j.sin}, dx, out);
}

template <class Config>
inline void ClosedLoop::derivative_inline(const TimeSignals& signals, const ClosedLoopState& x,
                                          const PositionMeasurement& measured, ClosedLoopState& dx,
                                          ClosedLoopOutputs& out) const {
  const CosSin j = heading_cos_sin(x.eta()[3]);
  derivative<Config>(signals, x, j.cos, j.sin, measured, dx, out);
}

}  // namespace rovsmc
