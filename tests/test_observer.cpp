// The sliding-mode observer, eqs. (16)/(36) (adaptive gamma2, ASMO) and (62) (fixed gamma2,
// SMO), on a vehicle with a prescribed, known motion and no model error: the observer is fed
// the exact eta(t) and the force tau_obs that produces that motion in the nominal model.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "rovsmc/adaptive_gain.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

Vec4 random_vec4(std::mt19937& rng, double bound) {
  std::uniform_real_distribution<double> d(-bound, bound);
  return Vec4(d(rng), d(rng), d(rng), d(rng));
}

// ---- GainLaw ---------------------------------------------------------------------------------

TEST(GainLaw, FixedGainHasZeroDerivative) {
  const GainLaw law = GainLaw::fixed(Vec4(3.0, 2.0, 1.0, 0.5));
  EXPECT_FALSE(law.adaptive);
  EXPECT_EQ(law.initial, Vec4(3.0, 2.0, 1.0, 0.5));
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(law.derivative(random_vec4(rng, 10.0), random_vec4(rng, 10.0)), Vec4::Zero());
  }
}

TEST(GainLaw, AdaptiveDerivativeIsLeakyIntegralOfAbsS) {
  const Vec4 p(9.0, 1.0, 0.5, 20.0);
  const Vec4 eps(0.05, 0.1, 1.0, 0.01);
  const GainLaw law = GainLaw::adapted(p, eps, Vec4(0.1, 0.2, 0.3, 0.4));
  EXPECT_TRUE(law.adaptive);
  EXPECT_EQ(law.initial, Vec4(0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(law.rate, p);
  EXPECT_EQ(law.leakage, eps);
  std::mt19937 rng(2);
  for (int k = 0; k < 200; ++k) {
    const Vec4 gain = random_vec4(rng, 10.0);
    const Vec4 s = random_vec4(rng, 2.0);
    const Vec4 d = law.derivative(gain, s);
    for (int i = 0; i < 4; ++i) {
      const double expected = p[i] * (-eps[i] * gain[i] + std::abs(s[i]));
      EXPECT_NEAR(d[i], expected, 1e-14 * (1.0 + std::abs(expected)));
    }
  }
  // |s|, not s: a negative s drives the gain up as much as a positive one.
  EXPECT_EQ(law.derivative(Vec4::Zero(), Vec4::Constant(-0.3)),
            law.derivative(Vec4::Zero(), Vec4::Constant(0.3)));
  // Equilibrium at gain = |s| / eps.
  const Vec4 s(0.2, -0.4, 0.1, 0.0);
  const Vec4 equilibrium = s.cwiseAbs().cwiseQuotient(eps);
  EXPECT_LE(law.derivative(equilibrium, s).cwiseAbs().maxCoeff(), 1e-13);
}

// ---- Observer right-hand side ---------------------------------------------------------------

TEST(Observer, DerivativeIsTheObserverEquations) {
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  ObserverParameters parameters;
  parameters.gamma1 = Vec4(8.0, 7.0, 6.0, 5.0);
  parameters.gamma2 = GainLaw::adapted(Vec4::Constant(9.0), Vec4::Constant(0.05), Vec4::Zero());
  parameters.filter_time_constant = 0.02;
  const Observer observer(nominal, parameters);
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    ObserverState x;
    x.eta_hat = random_vec4(rng, 1.0);
    x.nu_hat = random_vec4(rng, 0.5);
    x.z = random_vec4(rng, 0.5);
    x.gamma2 = random_vec4(rng, 3.0).cwiseAbs();
    const Vec4 eta = random_vec4(rng, 1.0);
    const double psi = 2.0 * random_vec4(rng, 3.0)[0];
    const Vec4 tau = random_vec4(rng, 5.0);
    ObserverState rate;
    observer.derivative(x, eta, std::cos(psi), std::sin(psi), tau, rate);

    Mat4 j = Mat4::Identity();
    j(0, 0) = std::cos(psi);
    j(0, 1) = -std::sin(psi);
    j(1, 0) = std::sin(psi);
    j(1, 1) = std::cos(psi);
    Vec4 injection, sgn_z;
    for (int i = 0; i < 4; ++i) {
      const double e = eta[i] - x.eta_hat[i];
      injection[i] = parameters.gamma1[i] * (e > 0 ? 1.0 : (e < 0 ? -1.0 : 0.0));
      sgn_z[i] = x.z[i] > 0 ? 1.0 : (x.z[i] < 0 ? -1.0 : 0.0);
    }
    const Vec4 eta_hat_dot = j * x.nu_hat + injection;
    const Vec4 z_dot = (injection - x.z) / 0.02;
    // M0 nu_hat_dot = J^T (gamma2 sgn z) - C0 nu_hat - D0 nu_hat - g0 + tau.
    const Vec4 m0_nu_hat_dot =
        j.transpose() * x.gamma2.cwiseProduct(sgn_z) - nominal.coriolis(x.nu_hat) * x.nu_hat -
        nominal.damping_matrix(x.nu_hat) * x.nu_hat - nominal.restoring() + tau;
    const Vec4 gamma2_dot = 9.0 * (x.z.cwiseAbs() - 0.05 * x.gamma2);
    EXPECT_LE((rate.eta_hat - eta_hat_dot).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LE((rate.z - z_dot).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE((nominal.inertia().cwiseProduct(rate.nu_hat) - m0_nu_hat_dot).cwiseAbs().maxCoeff(),
              1e-12);
    EXPECT_LE((rate.gamma2 - gamma2_dot).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(Observer, InitialStateStartsTheGainAtItsLaw) {
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  const Observer smo(nominal, ntsmc_preset().observer);
  const Observer asmo(nominal, antsmc_preset().observer);
  const ObserverState a = smo.initial_state(Vec4::Constant(0.1), Vec4::Constant(-0.2));
  EXPECT_EQ(a.eta_hat, Vec4::Constant(0.1));
  EXPECT_EQ(a.nu_hat, Vec4::Constant(-0.2));
  EXPECT_EQ(a.z, Vec4::Zero());
  EXPECT_EQ(a.gamma2, Vec4::Constant(3.0));
  EXPECT_EQ(asmo.initial_state(Vec4::Zero(), Vec4::Zero()).gamma2, Vec4::Zero());
}

// ---- Convergence on a known motion ------------------------------------------------------------

// A smooth prescribed motion eta(t) with a turning heading, and everything derived from it.
struct Motion {
  Vec4 eta, eta_dot, eta_ddot;
};
Motion prescribed_motion(double t) {
  // x = 0.1 sin(0.5 t), y = 0.08 sin(0.7 t + 0.3), z = 0.05 sin(0.4 t) + 0.1,
  // psi = 0.5 sin(0.3 t) + 0.2.
  const Vec4 a(0.1, 0.08, 0.05, 0.5);
  const Vec4 w(0.5, 0.7, 0.4, 0.3);
  const Vec4 phase(0.0, 0.3, 0.0, 0.0);
  const Vec4 offset(0.0, 0.0, 0.1, 0.2);
  Motion m;
  for (int i = 0; i < 4; ++i) {
    const double angle = w[i] * t + phase[i];
    m.eta[i] = offset[i] + a[i] * std::sin(angle);
    m.eta_dot[i] = a[i] * w[i] * std::cos(angle);
    m.eta_ddot[i] = -a[i] * w[i] * w[i] * std::sin(angle);
  }
  return m;
}

Mat4 j_of(double psi) {
  Mat4 j = Mat4::Identity();
  j(0, 0) = std::cos(psi);
  j(0, 1) = -std::sin(psi);
  j(1, 0) = std::sin(psi);
  j(1, 1) = std::cos(psi);
  return j;
}
Mat4 dj_of(double psi) {
  Mat4 dj = Mat4::Zero();
  dj(0, 0) = -std::sin(psi);
  dj(0, 1) = -std::cos(psi);
  dj(1, 0) = std::cos(psi);
  dj(1, 1) = -std::sin(psi);
  return dj;
}

// nu = J^T eta_dot; nu_dot = psi_dot (dJ/dpsi)^T eta_dot + J^T eta_ddot.
Vec4 body_velocity(const Motion& m) {
  return j_of(m.eta[3]).transpose() * m.eta_dot;
}
Vec4 body_acceleration(const Motion& m) {
  return m.eta_dot[3] * dj_of(m.eta[3]).transpose() * m.eta_dot +
         j_of(m.eta[3]).transpose() * m.eta_ddot;
}

// The force that produces the motion in the nominal model: M0 nu_dot + C0 nu + D0 nu + g0.
Vec4 exact_force(const VehicleModel& nominal, const Motion& m) {
  const Vec4 nu = body_velocity(m);
  return nominal.inertia().cwiseProduct(body_acceleration(m)) + nominal.bias_forces(nu);
}

TEST(Observer, PrescribedMotionIsConsistentWithTheNominalModel) {
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  const double h = 1e-5;
  for (const double t : {0.0, 0.7, 3.1}) {
    const Motion m = prescribed_motion(t);
    // nu_dot from a finite difference of nu(t).
    const Vec4 fd =
        (body_velocity(prescribed_motion(t + h)) - body_velocity(prescribed_motion(t - h))) /
        (2.0 * h);
    EXPECT_LE((body_acceleration(m) - fd).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE(
        (nominal.acceleration(body_velocity(m), exact_force(nominal, m)) - body_acceleration(m))
            .cwiseAbs()
            .maxCoeff(),
        1e-14);
  }
}

// Observer state plus bookkeeping, integrated together by RK4:
// [eta_hat, nu_hat, z, gamma2, integral of gamma1 sgn(eta_tilde), integral of z].
using ObsVector = Eigen::Matrix<double, 24, 1>;

struct ConvergenceResult {
  double eta_reach_time = -1.0;      // first t with max |eta - eta_hat| < 1e-3 [s]
  double eta_error_after_0_1 = 0.0;  // max |eta - eta_hat| over t in [0.1, T] [m, rad]
  double nu_error_at_0_8 = 0.0;      // max |nu - nu_hat| at t = 0.8 [m/s, rad/s]
  double nu_error_after_2 = 0.0;     // max |nu - nu_hat| over t in [2, T]
  double z_vs_velocity_error = 0.0;  // max |z - J (nu - nu_hat)| over t in [1, T] [m/s]
  double window_mismatch = 0.0;      // max |10-ms mean of gamma1 sgn(eta_tilde) - z|, t >= 1
  double filter_identity = 0.0;      // max |int (injection - z) dt - T_f dz| over the windows
  Vec4 final_gamma2 = Vec4::Zero();
};

ConvergenceResult run_observer(const ObserverParameters& parameters, double duration, double h) {
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  const Observer observer(nominal, parameters);
  const auto rhs = [&](double t, const ObsVector& x, ObsVector& dx) {
    const Motion m = prescribed_motion(t);
    const double c = std::cos(m.eta[3]), s = std::sin(m.eta[3]);
    const ObserverState o{x.segment<4>(0), x.segment<4>(4), x.segment<4>(8), x.segment<4>(12)};
    ObserverState rate;
    observer.derivative(o, m.eta, c, s, exact_force(nominal, m), rate);
    dx.segment<4>(0) = rate.eta_hat;
    dx.segment<4>(4) = rate.nu_hat;
    dx.segment<4>(8) = rate.z;
    dx.segment<4>(12) = rate.gamma2;
    // The injection gamma1 sgn(eta - eta_hat), integrated to get its exact window average.
    dx.segment<4>(16) = rate.eta_hat - rotate(c, s, o.nu_hat);
    dx.segment<4>(20) = o.z;
  };

  // Start 0.2 off in every position and with a wrong velocity.
  const Motion m0 = prescribed_motion(0.0);
  const ObserverState initial = observer.initial_state(
      m0.eta - Vec4::Constant(0.2), body_velocity(m0) + Vec4(0.2, -0.15, 0.1, -0.2));
  ObsVector x = ObsVector::Zero();
  x.segment<4>(0) = initial.eta_hat;
  x.segment<4>(4) = initial.nu_hat;
  x.segment<4>(8) = initial.z;
  x.segment<4>(12) = initial.gamma2;

  const int n = static_cast<int>(std::lround(duration / h));
  const int window = static_cast<int>(std::lround(0.01 / h));  // 10 ms
  const int step_at_0_8 = static_cast<int>(std::lround(0.8 / h));
  ObsVector k1, k2, k3, k4, scratch;
  ObsVector window_start = x;
  ConvergenceResult r;
  for (int k = 1; k <= n; ++k) {
    rk4_step(rhs, (k - 1) * h, h, x, k1, k2, k3, k4, scratch);
    const double t = k * h;
    const Motion m = prescribed_motion(t);
    const double eta_error = (m.eta - x.segment<4>(0)).cwiseAbs().maxCoeff();
    const Vec4 nu_tilde = body_velocity(m) - x.segment<4>(4);
    const double nu_error = nu_tilde.cwiseAbs().maxCoeff();
    if (r.eta_reach_time < 0.0 && eta_error < 1e-3) r.eta_reach_time = t;
    if (t >= 0.1 - 1e-12) r.eta_error_after_0_1 = std::max(r.eta_error_after_0_1, eta_error);
    if (t >= 2.0 - 1e-12) r.nu_error_after_2 = std::max(r.nu_error_after_2, nu_error);
    if (k == step_at_0_8) r.nu_error_at_0_8 = nu_error;
    if (t >= 1.0 - 1e-12) {
      const Vec4 velocity_error = j_of(m.eta[3]) * nu_tilde;  // earth-fixed J (nu - nu_hat)
      r.z_vs_velocity_error =
          std::max(r.z_vs_velocity_error, (x.segment<4>(8) - velocity_error).cwiseAbs().maxCoeff());
    }
    if (k % window == 0) {
      const double span = window * h;
      const Vec4 injection_integral = x.segment<4>(16) - window_start.segment<4>(16);
      const Vec4 z_integral = x.segment<4>(20) - window_start.segment<4>(20);
      // The filter's own identity: int (injection - z) dt = T_f (z(t2) - z(t1)).
      const Vec4 identity =
          injection_integral - z_integral -
          parameters.filter_time_constant * (x.segment<4>(8) - window_start.segment<4>(8));
      r.filter_identity = std::max(r.filter_identity, identity.cwiseAbs().maxCoeff());
      if (t >= 1.0 - 1e-12) {
        r.window_mismatch = std::max(
            r.window_mismatch, (injection_integral / span - x.segment<4>(8)).cwiseAbs().maxCoeff());
      }
      window_start = x;
    }
  }
  r.final_gamma2 = x.segment<4>(12);
  return r;
}

void report(const char* name, double h, const ConvergenceResult& r) {
  std::cout << "[ measured ] " << name << ", h = " << h
            << " s: |eta - eta_hat| < 1e-3 first at t = " << r.eta_reach_time
            << " s; max |eta - eta_hat| for t >= 0.1 s = " << r.eta_error_after_0_1
            << "; max |nu - nu_hat| at 0.8 s = " << r.nu_error_at_0_8
            << ", for t >= 2 s = " << r.nu_error_after_2
            << "; max |z - J nu_tilde| for t >= 1 s = " << r.z_vs_velocity_error
            << "; max |10-ms mean of gamma1 sgn(eta_tilde) - z| = " << r.window_mismatch
            << "; final gamma2 = " << r.final_gamma2.transpose() << "\n";
}

constexpr double kStep = 2e-4;  // Section IV's RK4 step [s]

// With gamma1 = 8 and T_f = 0.005, the discontinuous injection evaluated in every RK4 stage
// moves z by gamma1 h / (2 T_f) = 0.16 m/s within a step, and leaves z at the step boundaries
// offset by about gamma1 h / (6 T_f) = 0.053 m/s from the injection's mean: that is the scale
// of the z tolerances below (1% of gamma1 for the window mean).
void expect_converges(const ConvergenceResult& r) {
  EXPECT_GT(r.eta_reach_time, 0.0);
  EXPECT_LT(r.eta_reach_time, 0.1);
  EXPECT_LT(r.eta_error_after_0_1, 1e-3);
  EXPECT_LT(r.nu_error_after_2, 0.02);
  // z tracks the average of the switching injection gamma1 sgn(eta_tilde) (itself +-8 m/s).
  EXPECT_LT(r.window_mismatch, 0.08);
  // The filter equation z_dot = (injection - z) / T_f, integrated over each window.
  EXPECT_LT(r.filter_identity, 1e-9);
}

TEST(Observer, FixedGainObserverConvergesOnAKnownMotion) {
  const ObserverParameters parameters = ntsmc_preset().observer;  // gamma1 = 8, gamma2 = 3
  ASSERT_FALSE(parameters.gamma2.adaptive);
  const ConvergenceResult r = run_observer(parameters, 4.0, kStep);
  report("SMO (gamma2 = 3)", kStep, r);
  expect_converges(r);
  EXPECT_EQ(r.final_gamma2, Vec4::Constant(3.0));
}

TEST(Observer, AdaptiveGainObserverConvergesOnAKnownMotion) {
  const ObserverParameters parameters = antsmc_preset().observer;  // gamma2 from 0
  ASSERT_TRUE(parameters.gamma2.adaptive);
  ASSERT_EQ(parameters.gamma2.initial, Vec4::Zero());
  const ConvergenceResult r = run_observer(parameters, 4.0, kStep);
  report("ASMO (gamma2 adaptive from 0)", kStep, r);
  expect_converges(r);
  // The gain has grown from 0, driven by |z| > 0, and stays bounded by max|z| / eps0.
  EXPECT_GT(r.final_gamma2.minCoeff(), 0.0);
  EXPECT_LT(r.final_gamma2.maxCoeff(), 0.5 / 0.05);
}

// z is the equivalent injection (gamma1 sgn(eta_tilde))_eq = J (nu - nu_hat). Its deviation from
// the earth-fixed velocity error is a discretisation effect of order gamma1 h / T_f: ten times
// smaller with a ten times smaller step.
TEST(Observer, EquivalentInjectionIsTheVelocityErrorAsTheStepShrinks) {
  const ObserverParameters parameters = ntsmc_preset().observer;
  const ConvergenceResult coarse = run_observer(parameters, 2.0, kStep);
  const ConvergenceResult fine = run_observer(parameters, 2.0, kStep / 10.0);
  report("SMO", kStep, coarse);
  report("SMO", kStep / 10.0, fine);
  const double scale = 8.0 / parameters.filter_time_constant;  // gamma1 / T_f [m/s^2]
  EXPECT_LT(coarse.z_vs_velocity_error, scale * kStep);
  EXPECT_LT(fine.z_vs_velocity_error, scale * kStep / 10.0);
  EXPECT_LT(fine.z_vs_velocity_error, 0.2 * coarse.z_vs_velocity_error);
  // The fine-step observer converges too.
  expect_converges(fine);
}

}  // namespace
}  // namespace rovsmc
