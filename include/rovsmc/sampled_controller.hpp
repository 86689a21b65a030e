// The deployable sampled-data controller: the paper's observer and control law (the same
// OutputFeedbackLaw the simulation evaluates) run once per control period T on a sampled
// position measurement, as a vehicle's main loop would call them.
//
// Timing of update k, at t_k = t_(k-1) + T, with the measurement y_k taken at t_k:
//
//   1. integrate the controller state xi = (eta_hat, nu_hat, z, gamma2, K) over
//      [t_(k-1), t_k] with N sub-steps of h = T / N (RK4, or explicit Euler; integrator.hpp),
//      everything else held (ZOH):
//        xi_dot = F(xi; y_k, psi_m = (y_k)_4, tau_obs = B f_(k-1), s_(k-1))
//      (observer eqs. 36/62 driven by the latest measurement and the command that was applied
//      over the interval; K_dot = p (-eps K + |s_(k-1)|), eq. 40, driven by the sliding
//      variable of the previous output, which was held with it);
//   2. output at t_k from the updated estimate and the reference sample r_k:
//        s_k, tau_k = law(eta_hat(t_k), nu_hat(t_k), psi_m, r_k, K(t_k))   (eqs. 37-41)
//        f_k = clamp(B+ tau_k)                                             (eq. 7)
//      or the bounded WLS allocation (thrusters.allocation; allocation.hpp), the same
//      function of tau_k as in the continuous loop;
//      f_k is to be applied, and held, until the next update.
//
// The first update after reset() has no interval behind it: it skips step 1 and computes the
// output from the reset estimate. Every later update integrates over exactly T, whatever `t`
// says (a late call is not compensated; `t` is reported back in the result).
//
// update() is real-time safe: no heap allocation, no exceptions, no I/O. The configuration is
// validated once, in the constructor.
//
// It fails safe (docs/kernel.md, "Bad inputs"): an input component that is not finite or beyond
// kKernelInputLimit is replaced (a measured one by the estimate's prediction, a reference one by
// the last one used, t by the previous t + T), a controller state that is not finite after the
// sub-steps is re-initialized from the measurement, and an output (tau, s, command) that is not
// finite becomes zero thrust; the result's status says which. The command is always finite
// (and within the thruster limits when they saturate), and with sane inputs the next update
// controls again, without a reset. Sane inputs take none of these paths: their results are
// the same bits as without the checks.
#pragma once

#include <cstdint>
#include <string>

#include "rovsmc/integrator.hpp"
#include "rovsmc/output_feedback.hpp"

namespace rovsmc {

/// An input component of update() is usable when it is finite and its magnitude is at most
/// this, in its own unit (m and rad; m/s and rad/s; m/s^2 and rad/s^2): a position 10^6 km from
/// the origin of a vehicle's local frame, or a speed of 10^9 m/s, is a fault upstream (a
/// sensor's, a guidance's), not a place to go. Anything larger is treated as non-finite.
inline constexpr double kKernelInputLimit = 1e9;

/// What one update found wrong and replaced (docs/kernel.md, "Bad inputs"): bits of
/// UpdateStatus::flags. The values are the C API's ROVSMC_FLAG_* (rovsmc_c.h).
enum class UpdateFlag : std::uint32_t {
  /// t not finite: the update ran at, and reports, the previous t + T (0 at a first update).
  time_invalid = 1u << 0,
  /// A measured component not usable: the estimate's prediction for t_k stood in for it.
  measurement_rejected = 1u << 1,
  /// A reference component not usable: the last one used was held (eta_d: with zero
  /// derivatives on that DOF; before any usable eta_d, the estimate).
  reference_held = 1u << 2,
  /// The controller state was not finite after the sub-steps: re-initialized from the
  /// measurement (eta_hat = y, nu_hat = 0, z = 0, gamma2 and K at their initial values).
  state_reset = 1u << 3,
  /// tau, s or the command not finite: zero thrust commanded (tau = s = 0).
  command_replaced = 1u << 4,
};

/// Every flag, in bit order.
inline constexpr UpdateFlag kUpdateFlags[] = {
    UpdateFlag::time_invalid, UpdateFlag::measurement_rejected, UpdateFlag::reference_held,
    UpdateFlag::state_reset, UpdateFlag::command_replaced};

/// "time_invalid", "measurement_rejected", "reference_held", "state_reset",
/// "command_replaced": the names C and Python use too.
constexpr const char* name(UpdateFlag flag) {
  switch (flag) {
    case UpdateFlag::time_invalid:
      return "time_invalid";
    case UpdateFlag::measurement_rejected:
      return "measurement_rejected";
    case UpdateFlag::reference_held:
      return "reference_held";
    case UpdateFlag::state_reset:
      return "state_reset";
    case UpdateFlag::command_replaced:
      return "command_replaced";
  }
  return "unknown";
}

/// The flags of one update; none set (ok()): every input was used as given.
struct UpdateStatus {
  std::uint32_t flags = 0;  ///< UpdateFlag bits

  bool ok() const noexcept { return flags == 0; }
  bool has(UpdateFlag flag) const noexcept {
    return (flags & static_cast<std::uint32_t>(flag)) != 0;
  }
  void set(UpdateFlag flag) noexcept { flags |= static_cast<std::uint32_t>(flag); }
};

struct ClosedLoopParameters;
class SampledController;

namespace detail {
/// Makes `kernel`'s later updates integrate their sub-steps in the general body (RunTime,
/// compiled_configuration.hpp) whatever its configuration: for tests, which compare the
/// compiled body's bits with it (tests/test_sampled_controller.cpp).
void use_general_substeps(SampledController& kernel) noexcept;
}  // namespace detail

/// Everything the kernel needs. Defaults: the paper's nominal model (0.8 x Table I), Table I's
/// thrusters, ANTSMC (Table II), 100 Hz with 50 RK4 sub-steps (h = 0.2 ms, the paper's step).
struct SampledControllerParameters {
  /// The model the observer and the law use (M0, C0, D0, g0).
  VehicleParameters nominal_vehicle = scaled(VehicleParameters{}, 0.8);
  ThrusterParameters thrusters;  ///< allocation B+, limits (the lag is not used here)
  ControllerParameters controller = antsmc_preset();
  double period = 0.01;  ///< T, the control period [s], > 0
  int substeps = 50;     ///< N, sub-steps per period, 1 ... 100000, with T / N <= T_f
  /// The sub-steps' method. RK4 is the robust default; explicit Euler costs a quarter per
  /// sub-step and wants an even N with h <= 0.25 ms (docs/kernel.md compares them).
  Integrator integrator = Integrator::rk4;
};

/// Throws std::invalid_argument naming the first invalid field, its value and the allowed
/// range, e.g. "SampledControllerParameters.period: -1 is out of range; allowed: period > 0 [s]".
/// The nominal vehicle, thrusters and controller take the scenario's ranges and messages
/// (docs/scenario-keys.md), e.g. "...nominal_vehicle.weight: 0 is out of range; allowed:
/// weight > 0"; a non-finite value "is not a finite number".
void validate(const SampledControllerParameters& parameters);

/// The kernel a closed loop's sampled controller is, on the plant step `step` [s]: the loop's
/// nominal model (nominal_parameters()), thrusters and controller, the period of
/// loop.sampling.period_steps(step) whole plant steps, loop.sampling.resolved_substeps(step)
/// sub-steps and its integrator. simulate() runs exactly this kernel, so one built from the
/// same parameters gives the simulation's commands bit for bit. Throws std::invalid_argument
/// when loop.sampling is continuous (rate_hz 0: no period). Does not validate (the kernel's
/// constructor does).
/// Why the kernel refuses a composition other than the paper's (composition.hpp).
std::string kernel_composition_refusal(const ControllerParameters& controller);

SampledControllerParameters sampled_controller_parameters(const ClosedLoopParameters& loop,
                                                          double step);

/// The result of one update: what to apply and what the controller believes.
struct SampledControllerResult {
  double time = 0.0;                            ///< t_k given to update() [s]
  ThrustVector command = ThrustVector::Zero();  ///< f_k, thruster commands to hold [N]
  Vec4 tau = Vec4::Zero();                      ///< tau_k, before allocation [N, N m]
  Vec4 eta_hat = Vec4::Zero();                  ///< estimate at t_k, earth-fixed [m, rad]
  Vec4 nu_hat = Vec4::Zero();                   ///< estimate at t_k, body-fixed [m/s, rad/s]
  Vec4 sliding_variable = Vec4::Zero();         ///< s_k
  Vec4 switching_gain = Vec4::Zero();           ///< K (K_hat when adapted) [m/s^2, rad/s^2]
  Vec4 gamma2 = Vec4::Zero();                   ///< observer gain gamma2 (gamma2_hat) [N, N m]
  int allocation_iterations = 0;     ///< wls active-set iterations of f_k (pseudoinverse: 0)
  bool allocation_converged = true;  ///< false: wls stopped at max_iterations (f_k feasible)
  UpdateStatus status;               ///< what was wrong with the inputs or the state, and replaced
};

/// The observer-based controller as a sampled-data component. Owns its state; not
/// thread-safe (one instance per vehicle), cheap to copy.
class SampledController {
 public:
  /// Validates `parameters` (see validate()); throws std::invalid_argument. Starts reset to
  /// eta_hat = nu_hat = 0.
  explicit SampledController(const SampledControllerParameters& parameters = {});

  const SampledControllerParameters& parameters() const { return parameters_; }
  /// The controller's equations, shared with the continuous simulation.
  const OutputFeedbackLaw& law() const { return law_; }

  /// Back to the start: estimate (eta_hat0, nu_hat0), z = 0, gamma2 and K at their laws'
  /// initial values, nothing held (no reference used yet); the next update() is a first one.
  /// A non-finite estimate is re-initialized from the measurement by that update
  /// (UpdateFlag::state_reset).
  void reset(const Vec4& eta_hat0, const Vec4& nu_hat0) noexcept;

  /// One control period (see the header comment). `reference`: eta_d, eta_d_dot, eta_d_ddot
  /// at t_k, from any source (SignalSample is three plain 4-vectors). Any values: unusable
  /// ones are replaced and flagged in the result's status (the header comment).
  const SampledControllerResult& update(double t, const Vec4& measured_eta,
                                        const SignalSample& reference) noexcept;
  /// The same, with the reference's three vectors given apart (a vehicle's own guidance).
  const SampledControllerResult& update(double t, const Vec4& measured_eta, const Vec4& eta_d,
                                        const Vec4& eta_d_dot, const Vec4& eta_d_ddot) noexcept;

  /// The controller state after the latest update (or reset).
  const ControllerState& state() const { return state_; }
  /// The latest result (zero before the first update).
  const SampledControllerResult& result() const { return result_; }
  /// Number of updates since the last reset.
  long long updates() const { return updates_; }
  /// Whether the latest update's sub-steps ran in the body compiled for a closed loop (the
  /// observer and the gain laws without the open-loop switch, RK4's stages unrolled) rather
  /// than the general one (open loop); false before any sub-step since the last reset. Written
  /// by the body itself. Both give the same bits.
  bool substeps_compiled() const { return substeps_compiled_; }

 private:
  SampledControllerParameters parameters_;
  OutputFeedbackLaw law_;
  double substep_;  // h = T / N [s]
  ControllerState state_;
  ControllerOutput held_;  // the previous output: f_(k-1) and s_(k-1)
  // The reference the latest output used: what an unusable component holds (value NaN: no
  // eta_d used since the reset).
  SignalSample last_reference_;
  SampledControllerResult result_;
  long long updates_ = 0;
  bool substeps_compiled_ = false;
  bool general_substeps_ = false;  // detail::use_general_substeps

  friend void detail::use_general_substeps(SampledController& kernel) noexcept;

  // The fault paths, out of line (docs/kernel.md, "Bad inputs").
  Vec4 predicted_measurement(const Vec4& measured) const noexcept;
  SignalSample held_reference(const SignalSample& given) const noexcept;
};

}  // namespace rovsmc
