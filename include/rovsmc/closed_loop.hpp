// The whole output-feedback closed loop of Section IV as one ODE: plant (eta, nu), thruster
// forces f, observer (eta_hat, nu_hat, z, gamma2) and the switching gain K. The controller and
// the allocation are evaluated inside every call (a continuous-time controller).
//
//   plant:      eta_dot = J nu,  M nu_dot = B f + J^T d(t) - C(nu) nu - D(nu) nu - g
//   thrusters:  f_dot = (f_cmd - f) / T_thr,   f_cmd = clamp(B+ tau)
//   observer:   see observer.hpp, driven by the measured eta and tau_obs = B f_cmd
//   law:        see control_law.hpp, tau from eta_hat, nu_hat and eta_d
#pragma once

#include <optional>

#include "rovsmc/control_law.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/signals.hpp"
#include "rovsmc/thrusters.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

/// Number of states of the closed loop: 4 + 4 + 5 + 4 + 4 + 4 + 4 + 4.
inline constexpr int kStateSize = 33;

/// The closed loop's state as one vector, with named views. Plain value: copy, store, replay.
struct ClosedLoopState {
  using Vector = Eigen::Matrix<double, kStateSize, 1>;
  // Offsets of each block in `x`.
  static constexpr int kEta = 0, kNu = 4, kThrust = 8, kEtaHat = 13, kNuHat = 17, kFilter = 21,
                       kGamma2 = 25, kGain = 29;

  Vector x = Vector::Zero();

  auto eta() { return x.segment<4>(kEta); }  ///< earth-fixed position [m, rad]
  auto eta() const { return x.segment<4>(kEta); }
  auto nu() { return x.segment<4>(kNu); }  ///< body-fixed velocity [m/s, rad/s]
  auto nu() const { return x.segment<4>(kNu); }
  auto thrust() { return x.segment<5>(kThrust); }  ///< actual thruster forces f [N]
  auto thrust() const { return x.segment<5>(kThrust); }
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
};

/// Human-readable name of state component i ("eta.x", "nu_hat.r", "thrust.u3", ...).
const char* state_name(int i);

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
};

/// The parameters of the nominal model the observer and the controller use: nominal_vehicle
/// if given, else nominal_scale x plant.
VehicleParameters nominal_parameters(const ClosedLoopParameters& parameters);

/// Initial values (Section IV: eta = -0.2, nu = 0, eta_hat = 0, nu_hat = -0.2).
struct InitialConditions {
  Vec4 eta = Vec4::Constant(-0.2);
  Vec4 nu = Vec4::Zero();
  Vec4 eta_hat = Vec4::Zero();
  Vec4 nu_hat = Vec4::Constant(-0.2);
};

/// Quantities computed while evaluating the right-hand side, for logging and metrics.
struct ClosedLoopOutputs {
  Vec4 reference = Vec4::Zero();         ///< eta_d
  Vec4 tau = Vec4::Zero();               ///< controller output before allocation
  Vec5 command = Vec5::Zero();           ///< f_cmd = clamp(B+ tau)
  Vec4 sliding_variable = Vec4::Zero();  ///< s
};

/// The closed loop's right-hand side. Immutable after construction; thread-safe to share.
class ClosedLoop {
 public:
  explicit ClosedLoop(const ClosedLoopParameters& parameters = {});

  const ClosedLoopParameters& parameters() const { return parameters_; }
  const VehicleModel& plant() const { return plant_; }
  const VehicleModel& nominal_model() const { return nominal_; }
  const Thrusters& thrusters() const { return thrusters_; }
  const Observer& observer() const { return observer_; }
  const ControlLaw& control_law() const { return law_; }
  const SineSignal& reference() const { return reference_; }
  const SineSignal& disturbance() const { return disturbance_; }

  /// State at t = 0: thrust and filter zero, gains at their laws' initial values.
  ClosedLoopState initial_state(const InitialConditions& initial = {}) const;

  /// dx/dt at (t, x). Real-time safe: no allocation, no exceptions.
  void derivative(double t, const ClosedLoopState& x, ClosedLoopState& dx,
                  ClosedLoopOutputs& outputs) const;

 private:
  ClosedLoopParameters parameters_;
  VehicleModel plant_;
  VehicleModel nominal_;
  Thrusters thrusters_;
  Observer observer_;
  ControlLaw law_;
  SineSignal reference_;
  SineSignal disturbance_;
};

}  // namespace rovsmc

namespace rovsmc {

// Vector-space operations on the state, as the integrators need them (no allocation).
inline ClosedLoopState operator+(const ClosedLoopState& a, const ClosedLoopState& b) {
  return {a.x + b.x};
}
inline ClosedLoopState operator*(double h, const ClosedLoopState& a) {
  return {h * a.x};
}
inline ClosedLoopState& operator+=(ClosedLoopState& a, const ClosedLoopState& b) {
  a.x += b.x;
  return a;
}

}  // namespace rovsmc
