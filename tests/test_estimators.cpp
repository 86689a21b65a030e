// The estimators beside the paper's observer (docs/estimators.md): Levant's robust exact
// differentiator against the analytic derivative of a sine (finite-time convergence, the
// sampled accuracy's orders in the step, the noise's square-root law), and the linear Kalman
// filter on its own nominal model (the exact discretization against a numerical integration,
// convergence on a constant-velocity track, the covariance against the Riccati equation's
// fixed point, the innovations' and errors' statistics against chi-square bounds).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "rovsmc/kalman_estimator.hpp"
#include "rovsmc/levant_differentiator.hpp"
#include "rovsmc/random.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

// ---- Levant -----------------------------------------------------------------------------------

// y_i(t) = a_i sin(w_i t + phase_i), a different sine on each DOF.
const Vec4 kAmplitude(0.1, 0.2, 0.05, 0.3);
const Vec4 kOmega(0.5, 1.0, 2.0, 0.8);
const Vec4 kPhase(0.3, -1.0, 0.0, 2.0);

Vec4 sine(double t) {
  Vec4 y;
  for (int i = 0; i < kDof; ++i) y[i] = kAmplitude[i] * std::sin(kOmega[i] * t + kPhase[i]);
  return y;
}
Vec4 sine_rate(double t) {
  Vec4 y;
  for (int i = 0; i < kDof; ++i) {
    y[i] = kAmplitude[i] * kOmega[i] * std::cos(kOmega[i] * t + kPhase[i]);
  }
  return y;
}
/// sup |y''| = a w^2 per DOF.
Vec4 sine_acceleration_bound() {
  return kAmplitude.cwiseProduct(kOmega.cwiseAbs2());
}

struct LevantErrors {
  Vec4 position = Vec4::Zero();  // sup over the window of |z0 - y|
  Vec4 velocity = Vec4::Zero();  // of |z1 - y'|
  Vec4 settled = Vec4::Zero();   // the last time |z1 - y'| exceeded `band` [s]
};

/// The sampled differentiator (step()) on the sine sampled every tau from z0 = y(0), z1 = 0,
/// with uniform noise in [-eps, eps] (counter_uniform of (seed, k, DOF)); errors at the
/// samples t_k >= t_window, and the settling time to within `band` per DOF.
LevantErrors run_levant(const LevantParameters& p, double tau, double duration, double t_window,
                        double eps = 0.0, std::uint64_t seed = 7, Vec4 band = Vec4::Zero()) {
  const LevantDifferentiator d(p);
  LevantState state = LevantDifferentiator::initial_state(sine(0.0));
  LevantErrors e;
  const auto steps = static_cast<std::int64_t>(std::llround(duration / tau));
  for (std::int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * tau;
    Vec4 y = sine(t);
    for (int i = 0; i < kDof; ++i) {
      if (eps > 0.0) {
        y[i] += eps * (2.0 * counter_uniform(seed, static_cast<std::uint64_t>(k),
                                             static_cast<std::uint64_t>(i), 0) -
                       1.0);
      }
    }
    const Vec4 position_error = (state.z0 - sine(t)).cwiseAbs();
    const Vec4 velocity_error = (state.z1 - sine_rate(t)).cwiseAbs();
    for (int i = 0; i < kDof; ++i) {
      if (velocity_error[i] > band[i]) e.settled[i] = t;
    }
    if (t >= t_window) {
      e.position = e.position.cwiseMax(position_error);
      e.velocity = e.velocity.cwiseMax(velocity_error);
    }
    d.step(state, y, tau);
  }
  return e;
}

LevantParameters levant_for_sine(double margin = 2.0) {
  LevantParameters p;
  p.lipschitz = margin * sine_acceleration_bound();
  return p;
}

TEST(Levant, ParametersAreValidated) {
  EXPECT_FALSE(levant_problem(LevantParameters{}).has_value());
  LevantParameters p;
  p.lipschitz[2] = -1.0;
  auto problem = levant_problem(p);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->field, "lipschitz[2]");
  EXPECT_EQ(problem->problem, "-1 is out of range");
  EXPECT_EQ(problem->allowed, "lipschitz > 0");
  EXPECT_THROW(LevantDifferentiator{p}, std::invalid_argument);
  p = {};
  p.lambda0 = std::nan("");
  problem = levant_problem(p);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->field, "lambda0");
  EXPECT_EQ(problem->problem, "nan is not a finite number");
  try {
    LevantDifferentiator d(p);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "LevantParameters.lambda0: nan is not a finite number; allowed: a finite number");
  }
}

TEST(Levant, DerivativeIsLevantsRecursiveForm) {
  LevantParameters p;
  p.lipschitz = Vec4(4.0, 1.0, 0.25, 9.0);
  const LevantDifferentiator d(p);
  LevantState s{Vec4(0.5, -0.04, 0.0, 1.0), Vec4(0.1, 0.2, -0.3, 0.4)};
  const Vec4 y(0.25, 0.0, 0.0, 0.0);  // e = (0.25, -0.04, 0, 1)
  LevantState rate;
  d.derivative(s, y, rate);
  // z0_dot = z1 - 1.5 L^(1/2) |e|^(1/2) sgn(e), z1_dot = -1.1 L sgn(e); sgn(0) = 0.
  EXPECT_DOUBLE_EQ(rate.z0[0], 0.1 - 1.5 * 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(rate.z0[1], 0.2 + 1.5 * 1.0 * 0.2);
  EXPECT_DOUBLE_EQ(rate.z0[2], -0.3);
  EXPECT_DOUBLE_EQ(rate.z0[3], 0.4 - 1.5 * 3.0 * 1.0);
  EXPECT_EQ(rate.z1, Vec4(-1.1 * 4.0, 1.1 * 1.0, 0.0, -1.1 * 9.0));
}

TEST(Levant, BodyVelocityIsTheTransposedRotation) {
  const LevantState s{Vec4::Zero(), Vec4(0.3, -0.2, 0.1, 0.05)};
  const double psi = 0.7;
  const Vec4 nu = LevantDifferentiator::body_velocity(s, std::cos(psi), std::sin(psi));
  EXPECT_LT((rotation(psi) * nu - s.z1).norm(), 1e-15);
  EXPECT_EQ(LevantDifferentiator::earth_velocity(s), s.z1);
}

// Finite time: from z1(0) = 0 (an error of a w on each DOF) the velocity error enters a band
// of 10 L tau and stays there, after a time that does not shrink to zero nor grow with the
// step (the continuous differentiator's finite convergence time); halving tau moves it little.
TEST(Levant, ConvergesInFiniteTimeOnASine) {
  const LevantParameters p = levant_for_sine();
  const double tau = 1e-3;
  const LevantErrors coarse = run_levant(p, tau, 20.0, 10.0, 0.0, 7, 10.0 * p.lipschitz * tau);
  const LevantErrors fine =
      run_levant(p, tau / 2, 20.0, 10.0, 0.0, 7, 10.0 * p.lipschitz * tau / 2);
  for (int i = 0; i < kDof; ++i) {
    std::cout << "DOF " << i << ": settled within 10 L tau at " << coarse.settled[i]
              << " s (tau 1 ms), " << fine.settled[i] << " s (0.5 ms)\n";
    EXPECT_GT(coarse.settled[i], 0.0);
    EXPECT_LT(coarse.settled[i], 10.0);
    EXPECT_NEAR(fine.settled[i], coarse.settled[i], 0.25 * coarse.settled[i] + 0.05);
  }
}

// Levant's sampled accuracy: |z0 - y| <= mu0 L tau^2, |z1 - y'| <= mu1 L tau. The sup errors
// over the last 10 s of 20 at tau, tau/2, tau/4: the measured orders log2(e(tau) / e(tau/2)).
TEST(Levant, SampledAccuracyIsSecondOrderInPositionFirstInVelocity) {
  const LevantParameters p = levant_for_sine();
  const double tau = 2e-3;
  LevantErrors e[3];
  for (int j = 0; j < 3; ++j) e[j] = run_levant(p, tau / std::pow(2.0, j), 20.0, 10.0);
  for (int i = 0; i < kDof; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double position_order = std::log2(e[j].position[i] / e[j + 1].position[i]);
      const double velocity_order = std::log2(e[j].velocity[i] / e[j + 1].velocity[i]);
      std::cout << "DOF " << i << ", tau " << tau / std::pow(2.0, j) << ": position order "
                << position_order << ", velocity order " << velocity_order << " (velocity error "
                << e[j].velocity[i]
                << ", / L tau = " << e[j].velocity[i] / (p.lipschitz[i] * tau / std::pow(2.0, j))
                << ")\n";
      EXPECT_NEAR(position_order, 2.0, 0.35);
      EXPECT_NEAR(velocity_order, 1.0, 0.25);
    }
  }
}

// With noise of magnitude eps (and tau small enough that the sampling's L tau is negligible),
// |z1 - y'| = O((L eps)^(1/2)): four times the noise, twice the error. A linear differentiator
// would give four times; a saturated one, the same.
TEST(Levant, NoiseErrorGrowsAsTheSquareRootOfTheNoise) {
  const LevantParameters p = levant_for_sine();
  const double tau = 1e-4;
  const double eps = 1e-4;
  const LevantErrors small = run_levant(p, tau, 20.0, 10.0, eps);
  const LevantErrors large = run_levant(p, tau, 20.0, 10.0, 4.0 * eps);
  for (int i = 0; i < kDof; ++i) {
    const double ratio = large.velocity[i] / small.velocity[i];
    std::cout << "DOF " << i << ": velocity error " << small.velocity[i] << " at eps, "
              << large.velocity[i] << " at 4 eps, ratio " << ratio
              << "; / (L eps)^(1/2) = " << small.velocity[i] / std::sqrt(p.lipschitz[i] * eps)
              << "\n";
    EXPECT_NEAR(ratio, 2.0, 0.4);
  }
}

// The gain condition matters: with lambda0 L below sup |y''| the sliding mode on z0 = y cannot
// be kept and z1 does not follow y' (an error of the order of a w, not L tau).
TEST(Levant, TooSmallAGainLosesTheDerivative) {
  const LevantParameters good = levant_for_sine();
  const LevantParameters bad = levant_for_sine(0.5);  // lambda0 L = 0.55 a w^2
  const double tau = 1e-3;
  const LevantErrors e_good = run_levant(good, tau, 30.0, 15.0);
  const LevantErrors e_bad = run_levant(bad, tau, 30.0, 15.0);
  for (int i = 0; i < kDof; ++i) {
    EXPECT_LT(e_good.velocity[i], 5.0 * good.lipschitz[i] * tau);
    EXPECT_GT(e_bad.velocity[i], 0.1 * kAmplitude[i] * kOmega[i]);
  }
}

// The continuous form in the loop's RK4 with y held over each step: the same first order in
// the step for z1 (the discontinuity costs RK4 its fourth order).
TEST(Levant, Rk4WithHeldMeasurementIsFirstOrder) {
  const LevantParameters p = levant_for_sine();
  const LevantDifferentiator d(p);
  using State8 = Eigen::Matrix<double, 8, 1>;
  double errors[3];
  for (int j = 0; j < 3; ++j) {
    const double h = 2e-3 / std::pow(2.0, j);
    State8 x;
    x << sine(0.0), Vec4::Zero();
    State8 next, k1, k2, k3, k4, scratch;
    double sup = 0.0;
    const auto steps = static_cast<std::int64_t>(std::llround(20.0 / h));
    for (std::int64_t k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * h;
      if (t >= 10.0) sup = std::max(sup, (x.tail<4>() - sine_rate(t)).cwiseAbs().maxCoeff());
      const Vec4 y = sine(t);
      const auto rhs = [&](double, const State8& s, State8& r) {
        LevantState state{s.head<4>(), s.tail<4>()};
        LevantState rate;
        d.derivative(state, y, rate);
        r << rate.z0, rate.z1;
      };
      rk4_step(rhs, t, h, x, next, k1, k2, k3, k4, scratch);
      x = next;
    }
    errors[j] = sup;
  }
  for (int j = 0; j < 2; ++j) {
    const double order = std::log2(errors[j] / errors[j + 1]);
    std::cout << "RK4, h " << 2e-3 / std::pow(2.0, j) << ": sup velocity error " << errors[j]
              << ", order " << order << "\n";
    EXPECT_NEAR(order, 1.0, 0.3);
  }
}

// ---- Kalman -----------------------------------------------------------------------------------

VehicleModel nominal_model() {
  return VehicleModel(scaled(VehicleParameters{}, 0.8));
}

using Mat8 = KalmanMatrix;
using Vec8 = KalmanVector;

/// The filter after `steps` steps at heading (c, s) with y = 0, tau = 0: P at its fixed point.
KalmanState steady_state(const KalmanEstimator& filter, double c, double s, int steps = 20000) {
  KalmanState state = filter.initial_state(Vec4::Zero());
  for (int k = 0; k < steps; ++k) filter.step(state, Vec4::Zero(), Vec4::Zero(), c, s);
  return state;
}

/// The consistency tests' filter: measurement std `std`, q = (0.05, 0.05, 0.02, 0.1).
KalmanParameters consistency_parameters(const Vec4& std) {
  KalmanParameters p;
  p.measurement_std = std;
  p.acceleration_psd = Vec4(0.05, 0.05, 0.02, 0.1);
  return p;
}
/// Its true measurement std, and its heading.
const Vec4 kConsistencyStd(0.02, 0.02, 0.01, 0.01);
constexpr double kConsistencyHeading = 0.3;

TEST(Kalman, ParametersAreValidated) {
  EXPECT_FALSE(kalman_problem(KalmanParameters{}).has_value());
  KalmanParameters p;
  p.measurement_std[1] = 0.0;
  const auto problem = kalman_problem(p);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->field, "measurement_std[1]");
  EXPECT_EQ(problem->problem, "0 is out of range");
  EXPECT_EQ(problem->allowed, "measurement_std > 0");
  EXPECT_THROW(KalmanEstimator(nominal_model(), p), std::invalid_argument);
  p = {};
  p.period = -0.01;
  ASSERT_TRUE(kalman_problem(p).has_value());
  EXPECT_EQ(kalman_problem(p)->field, "period");
}

TEST(Kalman, MeasurementNoiseFromTheSensor) {
  SensorParameters sensor;
  sensor.noise_std = Vec4(0.03, 0.0, 0.0, 0.004);
  sensor.quantization = Vec4(0.0, 0.012, 0.0, 0.003);
  sensor.bias = Vec4::Constant(0.5);  // not noise: no part of R
  KalmanParameters p;
  p.measurement_std[2] = 0.07;  // the sensor is exact on z: kept
  const KalmanParameters q = with_sensor_noise(p, sensor);
  EXPECT_DOUBLE_EQ(q.measurement_std[0], 0.03);
  EXPECT_DOUBLE_EQ(q.measurement_std[1], 0.012 / std::sqrt(12.0));
  EXPECT_EQ(q.measurement_std[2], 0.07);
  EXPECT_DOUBLE_EQ(q.measurement_std[3], std::sqrt(0.004 * 0.004 + 0.003 * 0.003 / 12.0));
  EXPECT_FALSE(kalman_problem(q).has_value());
}

// F, the input response and Q_d against a numerical integration of the continuous model
// (A = [[0, J], [0, -M^-1 D]], forcing [0; M^-1 u], noise [0; I] w): RK4 at T / 4000 of
// x_dot = A x + b, and of the Lyapunov equation P_dot = A P + P A^T + G q G^T from 0. Both the
// series (x = d T / m < 0.5) and the closed forms (T = 1 s, x > 0.5), and zero damping.
TEST(Kalman, DiscretizationIsExact) {
  VehicleParameters vp = scaled(VehicleParameters{}, 0.8);
  for (const double period : {0.01, 1.0}) {
    for (const bool undamped_heave : {false, true}) {
      if (undamped_heave) vp.linear_damping.heave = 0.0;
      const VehicleModel model(vp);
      KalmanParameters p;
      p.period = period;
      p.acceleration_psd = Vec4(0.02, 0.03, 0.05, 0.07);
      const KalmanEstimator filter(model, p);
      const double psi = 0.6;
      const double c = std::cos(psi), s = std::sin(psi);
      Mat8 A = Mat8::Zero();
      A.topRightCorner<4, 4>() = rotation(psi);
      A.bottomRightCorner<4, 4>() =
          (-model.damping(Vec4::Zero()).cwiseQuotient(model.inertia())).asDiagonal();
      const Vec4 tau(3.0, -2.0, 1.0, 0.5);
      Vec8 b = Vec8::Zero();
      b.tail<4>() = (tau - model.restoring()).cwiseQuotient(model.inertia());
      Mat8 GqG = Mat8::Zero();
      GqG.bottomRightCorner<4, 4>() = p.acceleration_psd.asDiagonal();
      // Columns 0..7: Phi; column 8: the forced response from 0; then Q.
      using Aug = Eigen::Matrix<double, 8, 9>;
      Aug x = Aug::Zero();
      x.leftCols<8>().setIdentity();
      Mat8 Q = Mat8::Zero();
      const int n = 4000;
      const double h = period / n;
      Aug next, k1, k2, k3, k4, scratch;
      Mat8 qn, q1, q2, q3, q4, qs;
      for (int k = 0; k < n; ++k) {
        const auto flow = [&](double, const Aug& v, Aug& r) {
          r = A * v;
          r.col(8) += b;
        };
        rk4_step(flow, 0.0, h, x, next, k1, k2, k3, k4, scratch);
        x = next;
        const auto lyapunov = [&](double, const Mat8& P, Mat8& r) {
          r = A * P + P * A.transpose() + GqG;
        };
        rk4_step(lyapunov, 0.0, h, Q, qn, q1, q2, q3, q4, qs);
        Q = qn;
      }
      const Mat8 F = filter.transition(c, s);
      EXPECT_LT((F - x.leftCols<8>()).cwiseAbs().maxCoeff(), 1e-12) << period;
      KalmanState state;  // from zero, covariance zero: predict gives the forced response, Q_d
      filter.predict(state, tau, c, s);
      EXPECT_LT((state.x - x.col(8)).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + x.col(8).norm()))
          << period;
      const Mat8 Qd = filter.process_noise(c, s);
      EXPECT_LT((Qd - Q).cwiseAbs().maxCoeff(), 1e-12 * Q.cwiseAbs().maxCoeff()) << period;
      EXPECT_LT((state.covariance - Q).cwiseAbs().maxCoeff(), 1e-12 * Q.cwiseAbs().maxCoeff());
    }
  }
}

// Noise-free constant-velocity track, the heading constant: with the force that holds nu
// constant in the nominal linear model (tau = D0 nu + g0), the estimate converges to the true
// velocity from nu_hat = 0.
TEST(Kalman, ConvergesOnAConstantVelocityTrack) {
  const VehicleModel model = nominal_model();
  const KalmanParameters p;
  const KalmanEstimator filter(model, p);
  const double psi = 0.4;
  const double c = std::cos(psi), s = std::sin(psi);
  const Vec4 nu(0.2, -0.1, 0.05, 0.0);  // r = 0: the heading stays at psi
  const Vec4 tau = model.damping(Vec4::Zero()).cwiseProduct(nu) + model.restoring();
  const Vec4 eta0(1.0, 2.0, 3.0, psi);
  KalmanState state = filter.initial_state(eta0);
  double error_at_1s = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    const Vec4 eta = eta0 + rotation(psi) * nu * (k * p.period);
    filter.step(state, eta, tau, c, s);
    if (k == 100) error_at_1s = (state.nu_hat() - nu).norm();
  }
  std::cout << "|nu_hat - nu|: " << error_at_1s << " after 1 s, " << (state.nu_hat() - nu).norm()
            << " after 30 s\n";
  EXPECT_GT(error_at_1s, 1e-6);  // it starts wrong
  EXPECT_LT((state.nu_hat() - nu).norm(), 1e-9);
  EXPECT_LT((state.eta_hat() - (eta0 + rotation(psi) * nu * 30.0)).norm(), 1e-9);
}

/// The steady-state a posteriori covariance by the a priori Riccati recursion in its textbook
/// form P- = F (P- - P- H^T (H P- H^T + R)^-1 H P-) F^T + Q (not the filter's Joseph form).
Mat8 riccati_fixed_point(const Mat8& F, const Mat8& Q, const Mat4& R) {
  Mat8 prior = Q;
  for (int k = 0; k < 200000; ++k) {
    const Mat4 S = prior.topLeftCorner<4, 4>() + R;
    const Mat8 posterior = prior - prior.leftCols<4>() * S.inverse() * prior.topRows<4>();
    const Mat8 next = F * posterior * F.transpose() + Q;
    if ((next - prior).cwiseAbs().maxCoeff() <= 1e-18 * prior.cwiseAbs().maxCoeff()) break;
    prior = next;
  }
  const Mat4 S = prior.topLeftCorner<4, 4>() + R;
  return prior - prior.leftCols<4>() * S.inverse() * prior.topRows<4>();
}

TEST(Kalman, CovarianceConvergesToTheRiccatiSolution) {
  const VehicleModel model = nominal_model();
  KalmanParameters p;
  p.measurement_std = Vec4(0.02, 0.02, 0.01, 0.005);
  p.acceleration_psd = Vec4(0.01, 0.02, 0.005, 0.03);
  const KalmanEstimator filter(model, p);
  const double psi = -0.9;
  const double c = std::cos(psi), s = std::sin(psi);
  const KalmanState state = steady_state(filter, c, s);
  const Mat8 expected = riccati_fixed_point(filter.transition(c, s), filter.process_noise(c, s),
                                            filter.measurement_noise());
  const double relative =
      (state.covariance - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
  std::cout << "max |P - P_riccati| / max |P_riccati| = " << relative << "\n";
  EXPECT_LT(relative, 1e-9);
}

/// The truth: the filter's own discrete model with process noise w_k ~ N(0, Q_d) and
/// measurement noise v_k ~ N(0, R), from counter_normal of (seed, k, component). The filter
/// may assume another R (`filter_std`). Returns the normalized innovation squared summed
/// over `steps` (chi-square with 4 steps degrees of freedom when the filter is right) and the
/// normalized estimation error squared at every `spacing`-th step (`nees`, `nees_count`).
struct Consistency {
  double nis = 0.0;
  double nees = 0.0;
  int nees_count = 0;
};

Consistency run_consistency(const Vec4& truth_std, const Vec4& filter_std, int steps, int spacing,
                            std::uint64_t seed) {
  const VehicleModel model = nominal_model();
  const KalmanEstimator truth(model, consistency_parameters(truth_std));
  const KalmanEstimator filter(model, consistency_parameters(filter_std));
  const double c = std::cos(kConsistencyHeading), s = std::sin(kConsistencyHeading);
  const Mat8 F = truth.transition(c, s);
  const Mat8 L = truth.process_noise(c, s).llt().matrixL();
  const Vec4 tau(5.0, -3.0, 2.0, 0.4);
  KalmanState estimate = filter.initial_state(Vec4::Zero());
  // x(0) ~ N(x_hat(0), P(0)): the filter's prior is the truth's distribution.
  const Mat8 L0 = estimate.covariance.llt().matrixL();
  const auto normals = [&](std::uint64_t k, std::uint64_t key) {
    Vec8 n;
    for (int i = 0; i < 8; ++i) {
      n[i] = counter_normal(seed, k, key * 16 + static_cast<std::uint64_t>(i), 0);
    }
    return n;
  };
  Vec8 x = estimate.x + L0 * normals(0, 0);
  KalmanState forced;  // the truth's forced response over one period, from zero
  truth.predict(forced, tau, c, s);
  Consistency out;
  for (int k = 1; k <= steps; ++k) {
    const auto uk = static_cast<std::uint64_t>(k);
    x = F * x + forced.x + L * normals(uk, 1);
    const Vec4 y = x.head<4>() + truth_std.cwiseProduct(normals(uk, 2).head<4>());
    filter.predict(estimate, tau, c, s);
    Mat4 S;
    const Vec4 innovation = filter.update(estimate, y, &S);
    out.nis += innovation.dot(S.llt().solve(innovation));
    if (k % spacing == 0) {
      const Vec8 e = x - estimate.x;
      out.nees += e.dot(estimate.covariance.llt().solve(e));
      ++out.nees_count;
    }
  }
  return out;
}

// The innovations of a filter whose model is the truth's are independent, N(0, S_k): their
// normalized squares summed over N steps are chi-square with 4N degrees of freedom, mean 4N,
// std (8N)^(1/2); at N = 20000 the bound |NIS / 4N - 1| < 4 (8N)^(1/2) / 4N = 0.02 fails with
// probability 6e-5 for a right filter (and the seed is fixed). The state errors, sampled every
// 100 steps, are close to independent N(0, P) (the error dynamics' slowest mode has decayed by
// 0.93^100 = 5e-4 between samples: ErrorDynamicsDecayWithinTheConsistencySpacing): NEES, summed
// over the n samples, is chi-square with 8n degrees of freedom, so NEES / 8n is within
// 4 (2 / 8n)^(1/2) of 1. A filter that assumes twice the measurement std fails both.
TEST(Kalman, InnovationsAndErrorsMatchTheCovariance) {
  const Vec4& std_true = kConsistencyStd;
  const int steps = 20000;
  const int spacing = 100;
  const Consistency right = run_consistency(std_true, std_true, steps, spacing, 11);
  const double nis_ratio = right.nis / (4.0 * steps);
  const double nis_bound = 4.0 * std::sqrt(8.0 * steps) / (4.0 * steps);
  const double nees_ratio = right.nees / (8.0 * right.nees_count);
  const double nees_bound = 4.0 * std::sqrt(2.0 / (8.0 * right.nees_count));
  const Consistency wrong = run_consistency(std_true, 2.0 * std_true, steps, spacing, 11);
  const double wrong_nis = wrong.nis / (4.0 * steps);
  const double wrong_nees = wrong.nees / (8.0 * wrong.nees_count);
  std::cout << "NIS / 4N = " << nis_ratio << " (bound 1 +- " << nis_bound
            << "), NEES / 8n = " << nees_ratio << " (n = " << right.nees_count << ", bound 1 +- "
            << nees_bound << "); filter with 2 x R std: NIS / 4N = " << wrong_nis
            << ", NEES / 8n = " << wrong_nees << "\n";
  EXPECT_NEAR(nis_ratio, 1.0, nis_bound);
  EXPECT_NEAR(nees_ratio, 1.0, nees_bound);
  EXPECT_GT(std::abs(wrong_nis - 1.0), nis_bound);
  EXPECT_GT(std::abs(wrong_nees - 1.0), nees_bound);
}

// The slowest mode of the steady error dynamics, which sets the NEES test's spacing.
TEST(Kalman, ErrorDynamicsDecayWithinTheConsistencySpacing) {
  const KalmanEstimator filter(nominal_model(), consistency_parameters(kConsistencyStd));
  const double c = std::cos(kConsistencyHeading), s = std::sin(kConsistencyHeading);
  const KalmanState state = steady_state(filter, c, s);
  // Posterior error e+ = (I - K H) F e+ + ..., K the steady gain.
  const Mat8 F = filter.transition(c, s);
  const Mat8 prior = F * state.covariance * F.transpose() + filter.process_noise(c, s);
  const Mat4 S = prior.topLeftCorner<4, 4>() + filter.measurement_noise();
  const KalmanGain K = prior.leftCols<4>() * S.inverse();
  Mat8 A = Mat8::Identity();
  A.leftCols<4>() -= K;
  const double radius = (A * F).eigenvalues().cwiseAbs().maxCoeff();
  std::cout << "spectral radius of (I - K H) F: " << radius << ", ^100 = " << std::pow(radius, 100)
            << "\n";
  EXPECT_LT(std::pow(radius, 100), 1e-3);
}

}  // namespace
}  // namespace rovsmc
