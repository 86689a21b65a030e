#include "rovsmc/kalman_estimator.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "estimator_fields.hpp"

namespace rovsmc {

namespace {

// The functions of x = a T in the exact discretization (kalman_estimator.hpp), accurate for
// every x >= 0: below 0.5 their Taylor series (the closed forms cancel there: at x = 1e-3,
// phi2's x - 1 + e^-x loses 6 digits), above the closed forms (at most 1 digit lost).
struct DiscretizationFunctions {
  double phi1;         // (1 - e^-x) / x = sum_k (-x)^k / (k + 1)!
  double phi1_double;  // phi1(2 x)
  double phi2;         // (x - 1 + e^-x) / x^2 = sum_k (-x)^k / (k + 2)!
  double cross;  // (phi1(x) - phi1(2x)) / x = sum_{k>=1} (-1)^(k+1) (2^k - 1) x^(k-1) / (k+1)!
  double
      position;  // (1 - 2 phi1(x) + phi1(2x)) / x^2 = sum_{k>=2} (-1)^k (2^k - 2) x^(k-2) / (k+1)!
};

DiscretizationFunctions discretization_functions(double x) {
  DiscretizationFunctions f{};
  if (x >= 0.5) {
    const auto phi1 = [](double v) { return -std::expm1(-v) / v; };
    f.phi1 = phi1(x);
    f.phi1_double = phi1(2.0 * x);
    f.phi2 = (x + std::expm1(-x)) / (x * x);
    f.cross = (f.phi1 - f.phi1_double) / x;
    f.position = (1.0 - 2.0 * f.phi1 + f.phi1_double) / (x * x);
    return f;
  }
  // Terms of (2x)^k / (k + 1)! with 2x < 1: 30 terms leave less than 1e-32. The series of
  // cross and position, in powers of -x: (2^k - 1) (-x)^(k-1) / (k+1)! and
  // (2^k - 2) (-x)^(k-2) / (k+1)!.
  double power = 1.0;             // (-x)^k
  double power_before = 0.0;      // (-x)^(k-1), 0 at k = 0
  double power_two_before = 0.0;  // (-x)^(k-2), 0 at k <= 1
  double two_k = 1.0;             // 2^k
  double factorial = 1.0;         // (k + 1)!
  for (int k = 0; k < 30; ++k) {
    factorial *= static_cast<double>(k + 1);
    f.phi1 += power / factorial;
    f.phi1_double += two_k * power / factorial;
    f.phi2 += power / (factorial * static_cast<double>(k + 2));
    f.cross += (two_k - 1.0) * power_before / factorial;
    f.position += (two_k - 2.0) * power_two_before / factorial;
    power_two_before = power_before;
    power_before = power;
    power *= -x;
    two_k *= 2.0;
  }
  return f;
}

/// J(psi) as a matrix: its columns are rotate() of the unit vectors (one copy of J's formula).
Mat4 rotation_matrix(double cos_psi, double sin_psi) {
  Mat4 J;
  for (int i = 0; i < kDof; ++i) J.col(i) = rotate(cos_psi, sin_psi, Vec4::Unit(i));
  return J;
}

}  // namespace

std::optional<ParameterProblem> kalman_problem(const KalmanParameters& parameters) {
  detail::RangeCheck period;
  period.number(detail::kKalmanPeriod, parameters.period);
  if (period.problem) {
    return ParameterProblem{period.problem->field, period.problem->problem,
                            period.problem->allowed};
  }
  return detail::parameter_problem(parameters);
}

KalmanParameters with_sensor_noise(KalmanParameters parameters, const SensorParameters& sensor) {
  const Vec4 variance = sensor.noise_std.cwiseAbs2() + sensor.quantization.cwiseAbs2() / 12.0;
  for (int i = 0; i < kDof; ++i) {
    if (variance[i] > 0.0) parameters.measurement_std[i] = std::sqrt(variance[i]);
  }
  return parameters;
}

KalmanEstimator::KalmanEstimator(const VehicleModel& nominal_model,
                                 const KalmanParameters& parameters)
    : parameters_(parameters), restoring_(nominal_model.restoring()) {
  if (const auto problem = kalman_problem(parameters)) {
    throw std::invalid_argument("KalmanParameters." + problem->text());
  }
  const double T = parameters.period;
  const Vec4& mass = nominal_model.inertia();
  // D0_lin = -diag(X_u, ...) >= 0: the damping at nu = 0.
  const Vec4 damping = nominal_model.damping(Vec4::Zero());
  for (int i = 0; i < kDof; ++i) {
    const double x = damping[i] / mass[i] * T;
    const DiscretizationFunctions f = discretization_functions(x);
    const double q = parameters.acceleration_psd[i];
    velocity_decay_[i] = std::exp(-x);
    position_from_nu_[i] = T * f.phi1;
    velocity_from_force_[i] = T * f.phi1 / mass[i];
    position_from_force_[i] = T * T * f.phi2 / mass[i];
    noise_velocity_[i] = q * T * f.phi1_double;
    noise_cross_[i] = q * T * T * f.cross;
    noise_position_[i] = q * T * T * T * f.position;
  }
  measurement_variance_ = parameters.measurement_std.cwiseAbs2();
}

KalmanState KalmanEstimator::initial_state(const Vec4& eta, const Vec4& nu) const {
  KalmanState state;
  state.eta_hat() = eta;
  state.nu_hat() = nu;
  state.covariance.setZero();
  state.covariance.diagonal() << parameters_.initial_position_std.cwiseAbs2(),
      parameters_.initial_velocity_std.cwiseAbs2();
  return state;
}

KalmanMatrix KalmanEstimator::transition(double cos_psi, double sin_psi) const {
  const Mat4 J = rotation_matrix(cos_psi, sin_psi);
  KalmanMatrix F = KalmanMatrix::Zero();
  F.topLeftCorner<kDof, kDof>().setIdentity();
  F.topRightCorner<kDof, kDof>() = J * position_from_nu_.asDiagonal();
  F.bottomRightCorner<kDof, kDof>() = velocity_decay_.asDiagonal();
  return F;
}

KalmanMatrix KalmanEstimator::process_noise(double cos_psi, double sin_psi) const {
  // The noise is a body-frame acceleration: the eta blocks are rotated by the held J.
  const Mat4 J = rotation_matrix(cos_psi, sin_psi);
  KalmanMatrix Q;
  Q.topLeftCorner<kDof, kDof>() = J * noise_position_.asDiagonal() * J.transpose();
  Q.topRightCorner<kDof, kDof>() = J * noise_cross_.asDiagonal();
  Q.bottomLeftCorner<kDof, kDof>() = Q.topRightCorner<kDof, kDof>().transpose();
  Q.bottomRightCorner<kDof, kDof>() = noise_velocity_.asDiagonal();
  return Q;
}

void KalmanEstimator::predict(KalmanState& state, const Vec4& tau, double cos_psi,
                              double sin_psi) const noexcept {
  const Vec4 force = tau - restoring_;
  const Vec4 nu = state.nu_hat();
  state.eta_hat() +=
      rotate(cos_psi, sin_psi,
             Vec4(position_from_nu_.cwiseProduct(nu) + position_from_force_.cwiseProduct(force)));
  state.nu_hat() = velocity_decay_.cwiseProduct(nu) + velocity_from_force_.cwiseProduct(force);
  const KalmanMatrix F = transition(cos_psi, sin_psi);
  const KalmanMatrix propagated = F * state.covariance * F.transpose();
  state.covariance = propagated + process_noise(cos_psi, sin_psi);
}

Vec4 KalmanEstimator::update(KalmanState& state, const Vec4& y,
                             Mat4* innovation_covariance) const noexcept {
  const Vec4 innovation = y - state.eta_hat();
  const KalmanMatrix& P = state.covariance;
  const Mat4 S = P.topLeftCorner<kDof, kDof>() + measurement_noise();
  // K = P H^T S^-1 = (S^-1 H P)^T, S symmetric positive definite (R > 0).
  const Eigen::LLT<Mat4> factor(S);
  const KalmanGain K =
      factor.solve(Eigen::Matrix<double, kDof, kKalmanStateSize>(P.topRows<kDof>())).transpose();
  state.x += K * innovation;
  // Joseph form: (I - K H) P (I - K H)^T + K R K^T, then symmetrized against rounding.
  KalmanMatrix A = KalmanMatrix::Identity();
  A.leftCols<kDof>() -= K;
  const KalmanMatrix joseph = A * P * A.transpose() + K * measurement_noise() * K.transpose();
  state.covariance = 0.5 * (joseph + joseph.transpose());
  if (innovation_covariance != nullptr) *innovation_covariance = S;
  return innovation;
}

}  // namespace rovsmc
