#include "rovsmc/sampled_controller.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "number_text.hpp"
#include "rovsmc/closed_loop.hpp"
#include "scenario_fields.hpp"

namespace rovsmc {

namespace {

[[noreturn]] void reject(const std::string& field, const std::string& problem,
                         const std::string& allowed) {
  throw std::invalid_argument("SampledControllerParameters." + field + ": " + problem +
                              "; allowed: " + allowed);
}

}  // namespace

void validate(const SampledControllerParameters& p) {
  // The scenario's rules (scenario_fields.hpp). A valid configuration is checked without
  // allocating (the sampled simulation builds its kernel inside simulate(), which allocates
  // nothing).
  detail::RangeCheck check;
  detail::fields(check, p);
  if (check.problem) reject(check.problem->field, check.problem->problem, check.problem->allowed);

  // Relations: the nominal inertia M0 = diag(m - X_udot, ...) positive definite, and the
  // sub-step resolving the equivalent-injection filter (z_dot = -z / T_f; explicit Euler is
  // stable for h < 2 T_f).
  const Vec4 added = p.nominal_vehicle.added_mass.vec();
  const Vec4 inertia = VehicleModel(p.nominal_vehicle).inertia();
  for (int i = 0; i < kDof; ++i) {
    if (!(inertia[i] > 0.0)) {
      reject("nominal_vehicle.added_mass[" + std::to_string(i) + "]",
             detail::shortest_text(added[i]) + " is out of range",
             "a value that keeps the inertia m - X_udot (I_z - N_rdot for yaw) > 0");
    }
  }
  const double t_f = p.controller.observer.filter_time_constant;
  const double h = p.period / p.substeps;
  if (h > t_f) {
    reject("substeps", std::to_string(p.substeps) + " is out of range",
           "substeps >= period / controller.observer.filter_time_constant = " +
               detail::shortest_text(p.period / t_f) + " (the sub-step period / substeps = " +
               detail::shortest_text(h) + " s must not exceed the filter time constant)");
  }
}

std::string kernel_composition_refusal(const ControllerParameters& c) {
  return std::string("observer.type ") + name(c.estimator) + " with law.type " + name(c.law_type) +
         ": the controller kernel (and the C API and rovsmc.Controller on it) runs the paper's "
         "composition, observer.type sliding_mode with law.type tsm; this one runs in the "
         "simulation (rovsmc run, study, tune, rovsmc.simulate; docs/baselines.md)";
}

SampledControllerParameters sampled_controller_parameters(const ClosedLoopParameters& loop,
                                                          double step) {
  if (!loop.controller.paper_composition()) {
    throw std::invalid_argument(kernel_composition_refusal(loop.controller));
  }
  if (!loop.sampling.sampled()) {
    throw std::invalid_argument(
        "a continuous controller (sampling.rate_hz = 0) has no control period; a kernel needs "
        "rate_hz > 0");
  }
  SampledControllerParameters k;
  k.nominal_vehicle = nominal_parameters(loop);
  k.thrusters = loop.thrusters;
  k.controller = loop.controller;
  k.period = static_cast<double>(loop.sampling.period_steps(step)) * step;  // whole plant steps
  k.substeps = loop.sampling.resolved_substeps(step);
  k.integrator = loop.sampling.integrator;
  return k;
}

namespace {
const SampledControllerParameters& validated(const SampledControllerParameters& p) {
  validate(p);
  return p;
}

// The law's output, once per update, out of line: inlined, its four preset bodies would share
// update() with the sub-step loop, which then runs with fewer free registers.
[[gnu::noinline]] void output_of(const OutputFeedbackLaw& law, double t,
                                 const ControllerState& state, const PositionMeasurement& y,
                                 const SignalSample& reference, ControllerOutput& out) {
  law.output(t, state, y.cos_psi, y.sin_psi, reference, out);
}

// The sub-steps' body in closed loop: OutputFeedbackLaw::derivative, the observer and the gain
// laws, reads no switch but the open loop's (the law's form, the allocation and the thrusters
// enter an update once, outside the sub-steps), so this is all a compiled body knows; for
// derivative() only (compiled_configuration.hpp). The boundary layer is not in the sub-steps,
// and a fixed gain is a masked rate (GainLaw::derivative), a value here as in every body.
struct ClosedLoopSubsteps {
  static constexpr bool kKnown = true;
  static constexpr LawForm kForm = LawForm::general;  // not read by derivative()
  static constexpr AllocationMethod kAllocation = AllocationMethod::pseudoinverse;  // not read
  static constexpr int kThrusters = 0;                                              // not read
  static constexpr bool kSensor = false;                                            // not read
};

// The N sub-steps of one period from `state` (update()'s step 1) in the body compiled for
// `Config` (ClosedLoopSubsteps, or RunTime: open loop), out of line and on local copies of the
// state and the held inputs: the stores of the stages then alias nothing the compiler has to
// reload (the law's constants, the inputs), and RK4's four stages run unrolled, each with the
// right-hand side inlined, the state and the constants in registers. Returns Config::kKnown:
// the body taken, written by the body itself (SampledController::substeps_compiled()).
template <class Config>
[[gnu::noinline]] bool integrate_period(const OutputFeedbackLaw& law,
                                        const ControllerInputs& inputs, Integrator integrator,
                                        int substeps, double h, ControllerState& state) noexcept {
  ControllerInputs held = inputs;
  held.observer_terms = nullptr;  // known here: the observer evaluates its terms in every stage
  const auto rhs = [&](double, const ControllerState& x, ControllerState& rate)
      __attribute__((always_inline)) {
    law.derivative<Config>(x, held, rate);
  };
  ControllerState x = state;
  ControllerState k1;
  if (integrator == Integrator::euler) {
    for (int i = 0; i < substeps; ++i) euler_step(rhs, 0.0, h, x, k1);
  } else {
    ControllerState k2, k3, k4, scratch;
    for (int i = 0; i < substeps; ++i) {
      rk4_step<Rk4Stages::unrolled>(rhs, 0.0, h, x, k1, k2, k3, k4, scratch);
    }
  }
  state = x;
  return Config::kKnown;
}

// A component update() takes as given: finite and within kKernelInputLimit (NaN fails `<=`).
bool usable(double v) {
  return std::abs(v) <= kKernelInputLimit;
}
[[gnu::always_inline]] inline bool usable(const Vec4& v) {
  return (v.array().abs() <= kKernelInputLimit).all();
}
}  // namespace

SampledController::SampledController(const SampledControllerParameters& p)
    : parameters_(validated(p)),
      law_(VehicleModel(p.nominal_vehicle), Thrusters(p.thrusters), p.controller),
      substep_(p.period / p.substeps) {
  reset(Vec4::Zero(), Vec4::Zero());
}

void SampledController::reset(const Vec4& eta_hat0, const Vec4& nu_hat0) noexcept {
  state_ = law_.initial_state(eta_hat0, nu_hat0);
  held_ = ControllerOutput{};
  last_reference_.value.setConstant(std::numeric_limits<double>::quiet_NaN());
  last_reference_.rate.setZero();
  last_reference_.acceleration.setZero();
  result_ = SampledControllerResult{};
  updates_ = 0;
  substeps_compiled_ = false;
}

Vec4 SampledController::predicted_measurement(const Vec4& measured) const noexcept {
  // Where the estimate puts the vehicle at t_k: eta_hat + T J(psi_hat) nu_hat (at a first
  // update, with no interval behind it, eta_hat). Over the sub-steps the injection
  // gamma1 sgn(y - eta_hat) on such a component then only keeps eta_hat on its own course.
  Vec4 predicted = state_.eta_hat();
  if (updates_ > 0) {
    const CosSin j = heading_cos_sin(predicted[3]);
    predicted += parameters_.period * rotate(j.cos, j.sin, state_.nu_hat());
  }
  Vec4 y = measured;
  for (int i = 0; i < kDof; ++i) {
    if (!usable(y[i])) y[i] = usable(predicted[i]) ? predicted[i] : 0.0;
  }
  return y;
}

SignalSample SampledController::held_reference(const SignalSample& given) const noexcept {
  SignalSample r;
  for (int i = 0; i < kDof; ++i) {
    if (usable(given.value[i])) {
      r.value[i] = given.value[i];
      r.rate[i] = usable(given.rate[i]) ? given.rate[i] : last_reference_.rate[i];
      r.acceleration[i] =
          usable(given.acceleration[i]) ? given.acceleration[i] : last_reference_.acceleration[i];
    } else {
      // No target on this DOF: stay at the last one used (before any, where the estimate is),
      // at rest. Holding its old velocity with a frozen position would drive the vehicle
      // against its own reference.
      const double last = last_reference_.value[i];
      r.value[i] = std::isnan(last) ? state_.eta_hat()[i] : last;
      r.rate[i] = 0.0;
      r.acceleration[i] = 0.0;
    }
  }
  return r;
}

const SampledControllerResult& SampledController::update(double t, const Vec4& measured_eta,
                                                         const SignalSample& reference) noexcept {
  // Every input is checked at once; replacements happen on the fault paths only, so that sane
  // inputs are used as they are, bit for bit.
  UpdateStatus status;
  if (!std::isfinite(t)) [[unlikely]] {
    t = updates_ > 0 ? result_.time + parameters_.period : 0.0;
    status.set(UpdateFlag::time_invalid);
  }
  Vec4 measured = measured_eta;
  if (!usable(measured)) [[unlikely]] {
    measured = predicted_measurement(measured_eta);
    status.set(UpdateFlag::measurement_rejected);
  }
  const PositionMeasurement y = PositionMeasurement::of(measured);
  if (updates_ > 0) {
    // 1. [t_(k-1), t_k]: y_k, f_(k-1) and s_(k-1) held; N sub-steps of h = T / N.
    const ControllerInputs held = law_.inputs(y, held_.command, held_.sliding_variable);
    // In the body compiled for a closed loop, or the general one (open loop; or a test's
    // detail::use_general_substeps): the one dispatch of compiled_configuration.hpp.
    const bool general = parameters_.controller.open_loop.enabled || general_substeps_;
    detail::with_constant<false, true>(general, [&]<bool General>() {
      using Config = std::conditional_t<General, RunTime, ClosedLoopSubsteps>;
      substeps_compiled_ = integrate_period<Config>(law_, held, parameters_.integrator,
                                                    parameters_.substeps, substep_, state_);
    });
  }
  if (!state_.x.allFinite()) [[unlikely]] {
    // Nothing in it can be trusted (a reset with non-finite values, or inputs extreme enough
    // to overflow the sub-steps): start over from the measurement, as reset(y, 0) would.
    state_ = law_.initial_state(y.eta, Vec4::Zero());
    status.set(UpdateFlag::state_reset);
  }
  // 2. Output at t_k from the updated estimate, the measured heading and r_k.
  const bool reference_usable =
      usable(reference.value) && usable(reference.rate) && usable(reference.acceleration);
  if (reference_usable) [[likely]] {
    last_reference_ = reference;
  } else {
    last_reference_ = held_reference(reference);
    status.set(UpdateFlag::reference_held);
  }
  output_of(law_, t, state_, y, last_reference_, held_);
  if (!(held_.tau.allFinite() && held_.sliding_variable.allFinite() && held_.command.allFinite()))
      [[unlikely]] {
    // Zero thrust is within every limit (max_backward < 0 < max_forward); s = 0 keeps K from
    // adapting on it, and the observer is told what was applied.
    held_.tau.setZero();
    held_.sliding_variable.setZero();
    held_.command.setZero();
    status.set(UpdateFlag::command_replaced);
  }
  ++updates_;

  result_.time = t;
  result_.command = held_.command;
  result_.tau = held_.tau;
  result_.eta_hat = state_.eta_hat();
  result_.nu_hat = state_.nu_hat();
  result_.sliding_variable = held_.sliding_variable;
  result_.switching_gain = state_.switching_gain();
  result_.gamma2 = state_.gamma2();
  result_.allocation_iterations = held_.allocation_iterations;
  result_.allocation_converged = held_.allocation_converged;
  result_.status = status;
  return result_;
}

const SampledControllerResult& SampledController::update(double t, const Vec4& measured_eta,
                                                         const Vec4& eta_d, const Vec4& eta_d_dot,
                                                         const Vec4& eta_d_ddot) noexcept {
  return update(t, measured_eta, SignalSample{eta_d, eta_d_dot, eta_d_ddot});
}

namespace detail {
void use_general_substeps(SampledController& kernel) noexcept {
  kernel.general_substeps_ = true;
}
}  // namespace detail

}  // namespace rovsmc
