// A linear Kalman filter on the nominal model, as practitioners run one on an ROV: state
// x = [eta; nu] (earth-fixed position, body-fixed velocity, 8), the measured position
// y = eta + v, v ~ N(0, R), and per DOF the nominal model's linear part
//
//   eta_dot = J(psi_m) nu                            (J held at the measured heading over a step)
//   M0 nu_dot = tau - D0_lin nu - g0 + M0 w,          w ~ white, E[w w^T] = diag(q) delta(t)
//
// M0 = diag(m - X_udot, ...), D0_lin = -diag(X_u, Y_v, Z_w, N_r), g0 the restoring force, all
// of the nominal model (vehicle.hpp); the Coriolis and quadratic-damping terms are left to the
// process noise w, a body-frame acceleration of spectral density q per DOF. Discretized exactly
// over the estimator's period T with tau and J held (zero-order hold), per DOF with
// a = d / m and x = a T:
//
//   nu+  = e^(-x) nu + T phi1(x) u / m                    u = tau - g0
//   eta+ = eta + J (T phi1(x) nu + T^2 phi2(x) u / m)
//   phi1(x) = (1 - e^(-x)) / x,  phi2(x) = (x - 1 + e^(-x)) / x^2   (1 and 1/2 at x = 0)
//
// and Q_d = integral over [0, T] of the response to w (docs/estimators.md writes the blocks).
// Each step predicts (x = F x + G u, P = F P F^T + Q_d) and then updates with y
// (K = P H^T (H P H^T + R)^-1, x += K (y - H x), P = (I - K H) P (I - K H)^T + K R K^T, the
// Joseph form), H = [I 0]. Fixed-size 8 x 8, real-time safe: no allocation, no exceptions.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "rovsmc/parameter_problem.hpp"
#include "rovsmc/sensor.hpp"
#include "rovsmc/types.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

inline constexpr int kKalmanStateSize = 2 * kDof;
using KalmanVector = Eigen::Matrix<double, kKalmanStateSize, 1>;
using KalmanMatrix = Eigen::Matrix<double, kKalmanStateSize, kKalmanStateSize>;
/// K: 8 x 4.
using KalmanGain = Eigen::Matrix<double, kKalmanStateSize, kDof>;

/// Defaults: the kernel's 100 Hz; q and R as starting values to tune (docs/estimators.md).
struct KalmanParameters {
  double period = 0.01;  ///< T, one predict + update per T [s], > 0
  /// q per DOF, body frame [(m/s^2)^2 s, (rad/s^2)^2 s], > 0.
  Vec4 acceleration_psd = Vec4::Constant(0.01);
  /// std of the position measurement per DOF [m, rad], > 0; with_sensor_noise() sets it from a
  /// sensor's noise and quantization.
  Vec4 measurement_std = Vec4::Constant(0.01);
  Vec4 initial_position_std = Vec4::Constant(0.1);  ///< sqrt of P(0)'s eta block [m, rad], > 0
  Vec4 initial_velocity_std = Vec4::Constant(0.1);  ///< of P(0)'s nu block [m/s, rad/s], > 0
};

/// `parameters` with R taken from the sensor where it says something: per DOF the variance
/// noise_std^2 + quantization^2 / 12 (white noise and a uniform rounding error) when that is
/// > 0; parameters.measurement_std where the sensor is exact on that DOF (R must be > 0). The
/// bias is not noise and is left out (a filter cannot tell it from the position).
KalmanParameters with_sensor_noise(KalmanParameters parameters, const SensorParameters& sensor);

/// The first invalid field of `parameters` (every value finite, each > 0), or none.
std::optional<ParameterProblem> kalman_problem(const KalmanParameters& parameters);

/// The filter's evolving quantities: the estimate and its covariance.
struct KalmanState {
  static constexpr int kEta = 0, kNu = kDof;
  KalmanVector x = KalmanVector::Zero();
  KalmanMatrix covariance = KalmanMatrix::Zero();

  auto eta_hat() { return x.segment<kDof>(kEta); }  ///< estimated position, earth [m, rad]
  auto eta_hat() const { return x.segment<kDof>(kEta); }
  auto nu_hat() { return x.segment<kDof>(kNu); }  ///< estimated velocity, body [m/s, rad/s]
  auto nu_hat() const { return x.segment<kDof>(kNu); }
};

/// The filter. Immutable; holds the per-DOF constants of the discretization.
class KalmanEstimator {
 public:
  /// Throws std::invalid_argument with kalman_problem()'s text.
  KalmanEstimator(const VehicleModel& nominal_model, const KalmanParameters& parameters);

  const KalmanParameters& parameters() const { return parameters_; }

  /// x(0) = [eta; nu], P(0) = diag(initial_position_std^2, initial_velocity_std^2).
  KalmanState initial_state(const Vec4& eta, const Vec4& nu = Vec4::Zero()) const;

  /// F over one period with J(psi) held (cosine and sine of the measured heading).
  KalmanMatrix transition(double cos_psi, double sin_psi) const;
  /// Q_d over one period with J(psi) held.
  KalmanMatrix process_noise(double cos_psi, double sin_psi) const;
  /// R = diag(measurement_std^2).
  Mat4 measurement_noise() const { return measurement_variance_.asDiagonal(); }

  /// Propagates the estimate over one period with the body force tau [N, N m] applied (B f of
  /// the period, held) and J at the measured heading.
  void predict(KalmanState& state, const Vec4& tau, double cos_psi, double sin_psi) const noexcept;
  /// Corrects with the measured position y [m, rad] (Joseph form). Returns the innovation
  /// y - eta_hat before the correction; `innovation_covariance`, if given, receives S.
  Vec4 update(KalmanState& state, const Vec4& y,
              Mat4* innovation_covariance = nullptr) const noexcept;
  /// predict, then update: the estimator's step at a new sample y.
  void step(KalmanState& state, const Vec4& y, const Vec4& tau, double cos_psi,
            double sin_psi) const noexcept {
    predict(state, tau, cos_psi, sin_psi);
    update(state, y);
  }

  /// The earth-fixed velocity J(psi_m) nu_hat [m/s, rad/s].
  static Vec4 earth_velocity(const KalmanState& state, double cos_psi, double sin_psi) {
    return rotate(cos_psi, sin_psi, state.nu_hat());
  }

 private:
  KalmanParameters parameters_;
  Vec4 restoring_;             // g0 [N, N m]
  Vec4 velocity_decay_;        // e^(-x)
  Vec4 position_from_nu_;      // T phi1(x) [s]
  Vec4 velocity_from_force_;   // T phi1(x) / m [s / kg]
  Vec4 position_from_force_;   // T^2 phi2(x) / m [s^2 / kg]
  Vec4 noise_position_;        // Q_d, eta-eta per DOF (body axes)
  Vec4 noise_cross_;           // Q_d, eta-nu
  Vec4 noise_velocity_;        // Q_d, nu-nu
  Vec4 measurement_variance_;  // R's diagonal
};

}  // namespace rovsmc
