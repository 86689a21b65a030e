// The output-feedback controller as one component: the observer (eqs. 36/62), the control law
// (eqs. 37-41, 63-65), its switching-gain law (eq. 40) and the allocation (eq. 7), with their
// 20 states (eta_hat, nu_hat, z, gamma2, K). Both the continuous closed loop (closed_loop.hpp,
// evaluated in every RK4 stage) and the sampled-data kernel (sampled_controller.hpp, integrated
// over a control period with the measurement and the command held) call these same functions: there
// is one copy of the controller's math.
//
//   output:     s, tau = law(eta_hat, nu_hat, psi_m, eta_d, K),  f_cmd = allocation(tau)
//               (clamp(B+ tau), or the bounded WLS of thrusters.allocation: allocation.hpp)
//   derivative: observer(eta_hat, nu_hat, z, gamma2; y, psi_m, tau_obs = B f_applied),
//               K_dot = p (-eps K + |s|)
//
// y is the measured position and psi_m = y_4 its heading: every rotation J(psi) inside the
// controller uses the measured heading, never the true one.
#pragma once

#include <cmath>

#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/control_law.hpp"
#include "rovsmc/heading.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/signals.hpp"
#include "rovsmc/state_arithmetic.hpp"
#include "rovsmc/thrusters.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Number of states of the controller: eta_hat, nu_hat, z, gamma2, K.
inline constexpr int kControllerStateSize = 20;

/// The controller's evolving quantities as one vector with named views (the same order as
/// components 13-32 of ClosedLoopState). Plain value.
struct ControllerState {
  using Vector = Eigen::Matrix<double, kControllerStateSize, 1>;
  static constexpr int kEtaHat = 0, kNuHat = 4, kFilter = 8, kGamma2 = 12, kGain = 16;

  Vector x = Vector::Zero();

  /// Evaluates a lazy combination of states (state_arithmetic.hpp) in one pass.
  template <class Expression>
  ControllerState& operator=(const StateExpression<Expression>& e) {
    detail::assign_by_packets(x, e.vector);
    return *this;
  }

  auto eta_hat() { return x.segment<4>(kEtaHat); }  ///< estimated position, earth [m, rad]
  auto eta_hat() const { return x.segment<4>(kEtaHat); }
  auto nu_hat() { return x.segment<4>(kNuHat); }  ///< estimated velocity, body [m/s, rad/s]
  auto nu_hat() const { return x.segment<4>(kNuHat); }
  auto filter() { return x.segment<4>(kFilter); }  ///< z, the equivalent injection [m/s]
  auto filter() const { return x.segment<4>(kFilter); }
  auto gamma2() { return x.segment<4>(kGamma2); }  ///< observer gain in use [N, N m]
  auto gamma2() const { return x.segment<4>(kGamma2); }
  auto switching_gain() { return x.segment<4>(kGain); }  ///< K in use [m/s^2, rad/s^2]
  auto switching_gain() const { return x.segment<4>(kGain); }
};

template <>
inline constexpr bool is_state<ControllerState> = true;

/// A position measurement with the cosine and sine of its heading, computed once.
struct PositionMeasurement {
  Vec4 eta = Vec4::Zero();  ///< measured earth-fixed position y [m, rad]
  double cos_psi = 1.0;     ///< cos(y_4), heading_cos_sin
  double sin_psi = 0.0;     ///< sin(y_4), heading_cos_sin

  static PositionMeasurement of(const Vec4& eta) {
    const CosSin j = heading_cos_sin(eta[3]);
    return {eta, j.cos, j.sin};
  }
};

/// What the controller computes at one instant.
struct ControllerOutput {
  Vec4 tau = Vec4::Zero();                      ///< commanded body force/moment [N, N m]
  ThrustVector command = ThrustVector::Zero();  ///< f_cmd = allocation(tau) [N]
  Vec4 sliding_variable = Vec4::Zero();         ///< s
  int allocation_iterations = 0;                ///< active-set iterations (wls; else 0)
  bool allocation_converged = true;             ///< false: wls stopped at max_iterations
};

/// The inputs of the controller's right-hand side besides its state. Constant over a control
/// period in the sampled-data kernel, so it is formed once per period there.
struct ControllerInputs {
  PositionMeasurement measured;          ///< y and its heading
  Vec4 observer_force = Vec4::Zero();    ///< tau_obs = B f_cmd of the applied command [N, N m]
  Vec4 sliding_variable = Vec4::Zero();  ///< s that drives the adaptive K (eq. 40)
  /// The observer's terms at the state and the measured heading when the caller has them
  /// (output() at the same state gives them), or null: the observer then evaluates them.
  const ObserverTerms* observer_terms = nullptr;
};

/// Observer + law + gain law + allocation. Immutable; holds the nominal model and the
/// thruster configuration. Inline, so that the closed loop's right-hand side stays one
/// optimizable function (no virtual calls).
class OutputFeedbackLaw {
 public:
  OutputFeedbackLaw(const VehicleModel& nominal_model, const Thrusters& thrusters,
                    const ControllerParameters& parameters)
      : parameters_(parameters),
        thrusters_(thrusters),
        observer_(nominal_model, parameters.observer),
        law_(nominal_model, parameters.law),
        excitations_(parameters.open_loop.excitations, parameters.open_loop.excitation_count) {}

  const ControllerParameters& parameters() const { return parameters_; }
  const Thrusters& thrusters() const { return thrusters_; }
  const Observer& observer() const { return observer_; }
  const ControlLaw& control_law() const { return law_; }

  /// eta_hat, nu_hat given; z = 0; gamma2 and K at their laws' initial values.
  ControllerState initial_state(const Vec4& eta_hat, const Vec4& nu_hat) const {
    const ObserverState o = observer_.initial_state(eta_hat, nu_hat);
    ControllerState s;
    s.eta_hat() = o.eta_hat;
    s.nu_hat() = o.nu_hat;
    s.filter() = o.z;
    s.gamma2() = o.gamma2;
    s.switching_gain() = parameters_.law.gain.initial;
    return s;
  }

  /// tau, s (eqs. 37-41) and f_cmd = allocation(tau) (eq. 7: clamp(B+ tau)) at `state`, with the
  /// measured heading's cosine and sine and the reference sample eta_d, eta_d_dot, eta_d_ddot.
  /// `state` is a ControllerState or anything with its named views (ClosedLoopState: no copy);
  /// `out` has ControllerOutput's tau, command, sliding_variable and allocation_*
  /// (ControllerOutput, ClosedLoopOutputs). A wls allocation starts cold, from the limits
  /// clamp(B+ tau) hits: the command is a function of tau alone, in the loop and the kernel
  /// alike (docs/allocation.md, "Warm start", for why not from the previous working set).
  /// `observer_terms`, if given, receives the law's C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0
  /// and J(psi) nu_hat (for ControllerInputs::observer_terms; untouched in open loop).
  /// `Config`: what is known of the configuration at compile time (compiled_configuration.hpp:
  /// a Compiled<...> of the loop's configuration(), or RunTime).
  template <class Config = RunTime, class State, class Output>
  [[gnu::always_inline]] void output(double t, const State& state, double cos_psi, double sin_psi,
                                     const SignalSample& reference, Output& out,
                                     ObserverTerms* observer_terms = nullptr) const {
    if (!Config::kKnown && parameters_.open_loop.enabled) [[unlikely]] {
      open_loop_output(t, out);
      return;
    }
    struct {  // ControlOutput's fields, all written by evaluate (no zeros stored first)
      Vec4 tau, sliding_variable, bias_forces, earth_velocity;
    } control;
    law_.evaluate<Config>(state.eta_hat(), state.nu_hat(), cos_psi, sin_psi, reference,
                          state.switching_gain(), control);
    out.tau = control.tau;
    out.sliding_variable = control.sliding_variable;
    allocate<Config>(control.tau, out);
    if (observer_terms != nullptr) *observer_terms = {control.bias_forces, control.earth_velocity};
  }

  /// The inputs of derivative(): y, the command applied (what the observer believes the
  /// thrusters were asked for) and the sliding variable driving K.
  template <class Config = RunTime>
  [[gnu::always_inline]] ControllerInputs inputs(const PositionMeasurement& measured,
                                                 const ThrustVector& applied_command,
                                                 const Vec4& sliding_variable) const {
    return {measured, thrusters_.body_force<Config::kThrusters>(applied_command), sliding_variable};
  }

  /// d/dt of the controller state: observer (eqs. 36/62) and K (eq. 40; zero when fixed).
  /// `state` and `rate` are ControllerStates or anything with their named views
  /// (ClosedLoopState: written in place).
  template <class Config = RunTime, class State, class Rate>
  [[gnu::always_inline]] void derivative(const State& state, const ControllerInputs& in,
                                         Rate& rate) const {
    if (!Config::kKnown && parameters_.open_loop.enabled) [[unlikely]] {
      rate.eta_hat().setZero();
      rate.nu_hat().setZero();
      rate.filter().setZero();
      rate.gamma2().setZero();
      rate.switching_gain().setZero();
      return;
    }
    const ObserverState o{state.eta_hat(), state.nu_hat(), state.filter(), state.gamma2()};
    ObserverState o_rate;
    if (in.observer_terms != nullptr) {
      observer_.derivative(o, in.measured.eta, in.measured.cos_psi, in.measured.sin_psi,
                           in.observer_force, *in.observer_terms, o_rate);
    } else {
      observer_.derivative(o, in.measured.eta, in.measured.cos_psi, in.measured.sin_psi,
                           in.observer_force, o_rate);
    }
    rate.eta_hat() = o_rate.eta_hat;
    rate.nu_hat() = o_rate.nu_hat;
    rate.filter() = o_rate.z;
    rate.gamma2() = o_rate.gamma2;
    rate.switching_gain() =
        parameters_.law.gain.derivative(state.switching_gain(), in.sliding_variable);
  }

 private:
  // Open loop: tau (or B f of the direct commands) and f_cmd: the constant part from start_time
  // on, zero before, plus the excitations (each zero outside its own interval).
  template <class Output>
  void open_loop_output(double t, Output& out) const {
    const OpenLoopParameters& o = parameters_.open_loop;
    out.sliding_variable.setZero();
    if (o.excitation_count > 0) {
      Vec4 tau = t < o.start_time ? Vec4::Zero() : o.tau;
      ThrustVector thrust = t < o.start_time ? ThrustVector::Zero() : o.thrust;
      excitations_.add(t, tau, thrust);
      if (o.direct_thrust) {
        out.command = thrusters_.clamp(thrust);
        out.tau = thrusters_.body_force(out.command);
      } else {
        out.tau = tau;
        allocate(tau, out);
      }
    } else if (t < o.start_time) {
      out.tau.setZero();
      out.command.setZero();
    } else if (o.direct_thrust) {
      out.command = thrusters_.clamp(o.thrust);
      out.tau = thrusters_.body_force(out.command);
    } else {
      out.tau = o.tau;
      allocate(o.tau, out);
    }
  }

 public:
  /// f_cmd of tau into `out` (its command and allocation_*), with the iterations: the one
  /// allocation of both outputs, for this law's and every other composition's
  /// (composition_controller.hpp).
  template <class Config = RunTime, class Output>
  [[gnu::always_inline]] void allocate(const Vec4& tau, Output& out) const {
    const Allocator& allocator = thrusters_.allocator();
    if (Config::kKnown ? Config::kAllocation == AllocationMethod::pseudoinverse
                       : allocator.parameters().method == AllocationMethod::pseudoinverse)
        [[likely]] {
      // The paper's clamp(B+ tau), straight into the output (no result to copy).
      if constexpr (Config::kThrusters > 0) {
        allocator.pseudoinverse_command<(Config::kThrusters + 3) / 4 * 4>(tau, out.command);
      } else {
        out.command = allocator.pseudoinverse_command(tau);
      }
      out.allocation_iterations = 0;
      out.allocation_converged = true;
      return;
    }
    const AllocationResult a = allocator.allocate(tau);
    out.command = a.command;
    out.allocation_iterations = a.iterations;
    out.allocation_converged = a.converged;
  }

 private:
  ControllerParameters parameters_;
  Thrusters thrusters_;
  Observer observer_;
  ControlLaw law_;
  ExcitationSet excitations_;  // parameters_.open_loop's, evaluated (after the hot members)
};

}  // namespace rovsmc
