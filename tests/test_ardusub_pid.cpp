// The ArduSub PID baseline (ardusub_pid.hpp): the sqrt controller against its analytic form,
// the filters against the first-order analytic, each loop's steady state on a 1-DOF mass with
// linear damping (zero error where ArduSub has an integrator, the analytic offset where it has
// none), anti-windup at the output limits, the fail-safe for bad inputs, the output scaling
// and the parameter checks.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "layouts.hpp"
#include "rovsmc/ardusub_pid.hpp"
#include "rovsmc/plant.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/signals.hpp"
#include "rovsmc/thrusters.hpp"

namespace rovsmc {
namespace {

constexpr double kGravity = 9.80665;  // GRAVITY_MSS

// --- sqrt controller --------------------------------------------------------------------------

TEST(ArduSubSqrtController, LinearNearZeroSquareRootBeyond) {
  const double p = 3.0;
  const double limit = 1.0;
  const double joint = limit / (p * p);  // L
  for (const double e : {-joint, -0.7 * joint, -1e-9, 0.0, 1e-9, 0.3 * joint, joint}) {
    EXPECT_DOUBLE_EQ(sqrt_controller(e, p, limit, 0.0), p * e) << e;
  }
  for (const double e : {1.0001 * joint, 2.0 * joint, 1.0, 10.0, 1e6}) {
    const double expected = std::sqrt(2.0 * limit * (e - 0.5 * joint));
    EXPECT_NEAR(sqrt_controller(e, p, limit, 0.0), expected, 1e-14 * expected) << e;
    EXPECT_DOUBLE_EQ(sqrt_controller(-e, p, limit, 0.0), -sqrt_controller(e, p, limit, 0.0));
  }
}

TEST(ArduSubSqrtController, ContinuousWithContinuousSlopeAtTheJoint) {
  const double p = 6.0;
  const double limit = 2.0943951023931954923;
  const double joint = limit / (p * p);
  const double h = 1e-7 * joint;
  // Values on both sides of the joint meet (the slope is p: |difference| ~ 2 p h).
  EXPECT_NEAR(sqrt_controller(joint - h, p, limit, 0.0), sqrt_controller(joint + h, p, limit, 0.0),
              2.5 * p * h);
  EXPECT_NEAR(sqrt_controller(joint, p, limit, 0.0), limit / p, 1e-15);
  // One-sided slopes: p on the linear side, and d/de sqrt(2 A (e - L/2)) = A / sqrt(...) -> p.
  const double g = 1e-6 * joint;
  const double left =
      (sqrt_controller(joint, p, limit, 0.0) - sqrt_controller(joint - g, p, limit, 0.0)) / g;
  const double right =
      (sqrt_controller(joint + g, p, limit, 0.0) - sqrt_controller(joint, p, limit, 0.0)) / g;
  EXPECT_NEAR(left, p, 1e-6 * p);
  EXPECT_NEAR(right, p, 1e-5 * p);
}

TEST(ArduSubSqrtController, LimitedToTheErrorOverOneStepAndSpecialCases) {
  const double dt = 0.0025;
  // p e / (e / dt) = p dt < 1 here, so only a large p reaches the bound.
  EXPECT_DOUBLE_EQ(sqrt_controller(0.01, 1000.0, 0.0, dt), 0.01 / dt);
  EXPECT_DOUBLE_EQ(sqrt_controller(-0.01, 1000.0, 0.0, dt), -0.01 / dt);
  EXPECT_DOUBLE_EQ(sqrt_controller(0.5, 2.0, 0.0, 0.0), 1.0);                         // no limit
  EXPECT_DOUBLE_EQ(sqrt_controller(0.5, 0.0, 4.0, 0.0), std::sqrt(2.0 * 4.0 * 0.5));  // no p
}

TEST(ArduSubSqrtController, InverseGivesBackTheError) {
  const double p = 1.0;
  const double limit = 1.0;
  for (const double v : {0.2, 0.999, 1.0, 2.0, 5.0}) {
    const double e = inverse_sqrt_controller(v, p, limit);
    EXPECT_NEAR(sqrt_controller(e, p, limit, 0.0), v, 1e-12) << v;
  }
  // The default xy correction speed of 2 m/s: L / 2 + v^2 / (2 A) = 0.5 + 2 = 2.5 m.
  EXPECT_DOUBLE_EQ(inverse_sqrt_controller(2.0, 1.0, 1.0), 2.5);
}

// --- filters ----------------------------------------------------------------------------------

// The parameters with a symmetric full scale on every DOF (or the given ones).
ArduSubPidParameters scaled(Vec4 positive, Vec4 negative) {
  ArduSubPidParameters p;
  p.full_scale_positive = positive;
  p.full_scale_negative = negative;
  validate(p);
  return p;
}

ArduSubPidInputs at_rest() {
  return {};
}

TEST(ArduSubPidFilters, LowPassAlphaIsArduPilotsFirstOrderStep) {
  const double dt = 0.0025;
  const double rc = 1.0 / (2.0 * std::numbers::pi * 5.0);
  EXPECT_DOUBLE_EQ(low_pass_alpha(dt, 5.0), dt / (dt + rc));
  EXPECT_DOUBLE_EQ(low_pass_alpha(dt, 0.0), 1.0);
}

// The yaw rate target filter (AC_ATC_SUB_RATE_YAW_FILT_HZ, 5 Hz) driven by the rate
// feed-forward alone (the heading error is zero): its step response is the discrete first-order
// 1 - (1 - alpha)^n, within the discretization error of the continuous 1 - exp(-t / RC); its
// gain at 5 Hz is the discrete transfer function's and within 2 % of 1 / sqrt(2) (-3 dB).
TEST(ArduSubPidFilters, YawRateFilterStepAndMinusThreeDecibelPoint) {
  const ArduSubPidParameters p = scaled(Vec4::Ones(), Vec4::Ones());
  const double dt = p.period;
  const double alpha = low_pass_alpha(dt, 5.0);
  const double rc = 1.0 / (2.0 * std::numbers::pi * 5.0);
  {
    ArduSubPidState s = ardusub_pid_reset();
    ArduSubPidInputs in = at_rest();
    ardusub_pid_update(p, s, in, dt);  // the filter starts at the first target, 0
    in.reference.rate[3] = 1.0;
    double worst = 0.0;
    for (int n = 1; n <= 400; ++n) {
      ardusub_pid_update(p, s, in, dt);
      const double discrete = 1.0 - std::pow(1.0 - alpha, n);
      ASSERT_NEAR(s.yaw_rate_target, discrete, 1e-12) << n;
      worst = std::max(worst, std::abs(s.yaw_rate_target - (1.0 - std::exp(-n * dt / rc))));
    }
    // |(1 + h)^-n - exp(-n h)| <= (h / 2) max_t t e^-t = h / (2 e), h = dt / RC = 0.0785.
    EXPECT_LT(worst, (dt / rc) / (2.0 * std::numbers::e));
  }
  {
    ArduSubPidState s = ardusub_pid_reset();
    ArduSubPidInputs in = at_rest();
    const double omega = 2.0 * std::numbers::pi * 5.0;
    double peak = 0.0;
    for (int n = 0; n < 4000; ++n) {  // 10 s; the transient (RC = 32 ms) is long gone after 5 s
      in.reference.rate[3] = std::sin(omega * n * dt);
      ardusub_pid_update(p, s, in, dt);
      if (n >= 2000) peak = std::max(peak, std::abs(s.yaw_rate_target));
    }
    const std::complex<double> z = std::polar(1.0, -omega * dt);
    const double discrete_gain = std::abs(alpha / (1.0 - (1.0 - alpha) * z));
    // The sampled peak of a 80-samples-per-period sine is within 1 - cos(pi / 80) of its amplitude.
    EXPECT_NEAR(peak, discrete_gain,
                discrete_gain * (1.0 - std::cos(std::numbers::pi / 80.0)) + 1e-9);
    EXPECT_NEAR(discrete_gain, 1.0 / std::sqrt(2.0), 0.02 / std::sqrt(2.0));
  }
}

// The motors' 2-Hz throttle filter (POSCONTROL_THROTTLE_CUTOFF_FREQ_HZ): with the acceleration
// feed-forward alone (P only, no error elsewhere), the throttle's PID input is constant, 0.002
// ACCZ_P 100 a = 0.1 a, and the bidirectional throttle follows the discrete first order from 0.
TEST(ArduSubPidFilters, ThrottleFollowsTheTwoHertzFirstOrder) {
  ArduSubPidParameters p = scaled(Vec4::Ones(), Vec4::Ones());
  p.acceleration_z_i = 0.0;
  const double alpha = low_pass_alpha(p.period, 2.0);
  ArduSubPidState s = ardusub_pid_reset();
  ArduSubPidInputs in = at_rest();
  in.reference.acceleration[2] = 2.0;
  for (int n = 1; n <= 800; ++n) {
    const ArduSubPidOutput out = ardusub_pid_update(p, s, in, p.period);
    ASSERT_NEAR(out.normalized[2], 0.2 * (1.0 - std::pow(1.0 - alpha, n)), 1e-13) << n;
  }
}

// --- steady states on a 1-DOF mass with linear damping ----------------------------------------

// m a = F - c v + d, integrated with RK4 over 10 sub-steps per control period, F held.
struct Axis {
  double mass;
  double damping;
  double disturbance;
  double position = 0.0;
  double velocity = 0.0;
  double acceleration(double force) const {
    return (force - damping * velocity + disturbance) / mass;
  }
  void advance(double force, double dt) {
    const int n = 10;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      const auto f = [&](double v) { return (force - damping * v + disturbance) / mass; };
      const double x0 = position;
      const double v0 = velocity;
      const double k1v = f(v0), k1x = v0;
      const double k2v = f(v0 + 0.5 * h * k1v), k2x = v0 + 0.5 * h * k1v;
      const double k3v = f(v0 + 0.5 * h * k2v), k3x = v0 + 0.5 * h * k2v;
      const double k4v = f(v0 + h * k3v), k4x = v0 + h * k3v;
      position = x0 + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      velocity = v0 + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
  }
};

// Runs DOF `dof` of the controller on `axis` for `seconds` (the other DOF at rest on their
// reference), with the reference value `target`; with `accelerometer`, the controller reads the
// axis's acceleration under the force it held over the last period (the IMU's vertical
// acceleration), else 0. Returns the last output.
ArduSubPidOutput run_axis(const ArduSubPidParameters& p, ArduSubPidState& s, Axis& axis, int dof,
                          double target, double seconds, bool accelerometer = false) {
  ArduSubPidOutput out;
  const int steps = static_cast<int>(std::lround(seconds / p.period));
  for (int k = 0; k < steps; ++k) {
    ArduSubPidInputs in = at_rest();
    in.measured_eta[dof] = axis.position;
    in.velocity[dof] = axis.velocity;  // heading 0: body = earth
    in.reference.value[dof] = target;
    if (accelerometer) in.acceleration_z = axis.acceleration(out.tau[dof]);
    out = ardusub_pid_update(p, s, in, p.period);
    axis.advance(out.tau[dof], p.period);
  }
  return out;
}

// Where ArduSub has an integrator (VELXY_I, ACCZ_I, RAT_YAW_I) the loop holds a step
// reference against a constant disturbance with no steady error.
TEST(ArduSubPidSteadyState, SurgeHoldsAStepAgainstADisturbanceWithTheVelocityIntegrator) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(30.0));
  ArduSubPidState s = ardusub_pid_reset();
  Axis surge{10.0, 5.0, 2.0};
  const ArduSubPidOutput out = run_axis(p, s, surge, 0, 0.5, 120.0);
  EXPECT_NEAR(surge.position, 0.5, 1e-4);
  EXPECT_NEAR(surge.velocity, 0.0, 1e-5);
  // The integrator holds the disturbance: tau = -d, forward = atan(a / g) / (pi / 4).
  EXPECT_NEAR(out.tau[0], -2.0, 1e-3);
  EXPECT_NEAR(s.velocity_xy_integrator[0],
              -kGravity * std::tan(std::numbers::pi / 4.0 * 2.0 / 30.0), 1e-3);
}

TEST(ArduSubPidSteadyState, YawHoldsAStepAgainstAMomentWithTheRateIntegrator) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(5.0), Vec4::Constant(5.0));
  ArduSubPidState s = ardusub_pid_reset();
  Axis yaw{1.0, 2.0, 0.2};
  const ArduSubPidOutput out = run_axis(p, s, yaw, 3, 0.3, 120.0);
  EXPECT_NEAR(yaw.position, 0.3, 1e-4);
  EXPECT_NEAR(out.tau[3], -0.2, 1e-4);
  EXPECT_NEAR(s.yaw_rate_integrator, -0.2 / 5.0, 1e-4);
}

// z with the accelerometer: the acceleration loop's integrator holds the disturbance.
TEST(ArduSubPidSteadyState, HeaveHoldsAStepWithTheAccelerationIntegrator) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(20.0), Vec4::Constant(25.0));
  ArduSubPidState s = ardusub_pid_reset();
  Axis heave{12.0, 8.0, 1.0};
  const ArduSubPidOutput out = run_axis(p, s, heave, 2, 0.2, 120.0, true);
  EXPECT_NEAR(heave.position, 0.2, 1e-4);
  EXPECT_NEAR(out.tau[2], -1.0, 1e-3);
}

// Where the loop is P only, a constant disturbance d leaves the analytic offset.
TEST(ArduSubPidSteadyState, POnlyLoopsLeaveTheAnalyticOffset) {
  {
    // z without accelerometer and with ACCZ_I = 0: heave = 2 0.001 ACCZ_P 100 VELZ_P POSZ_P e
    // = 2.4 e (the sqrt controller is linear below L = 1/9 m), tau = heave F- for heave < 0.
    ArduSubPidParameters p = scaled(Vec4::Constant(20.0), Vec4::Constant(25.0));
    p.acceleration_z_i = 0.0;
    ArduSubPidState s = ardusub_pid_reset();
    Axis heave{12.0, 8.0, 1.0};
    run_axis(p, s, heave, 2, 0.0, 60.0);
    const double gain = 2.0 * 0.001 * p.acceleration_z_p * 100.0 * p.velocity_z_p * p.position_z_p;
    EXPECT_NEAR(gain, 2.4, 1e-15);
    EXPECT_NEAR(heave.position, 1.0 / (gain * 25.0), 1e-6);
  }
  {
    // yaw with RAT_YAW_I = 0: yaw = RAT_YAW_P ANGLE_P e = 1.08 e (linear below 2.094 / 36 rad).
    ArduSubPidParameters p = scaled(Vec4::Constant(5.0), Vec4::Constant(4.0));
    p.rate_yaw_i = 0.0;
    ArduSubPidState s = ardusub_pid_reset();
    Axis yaw{1.0, 2.0, 0.2};
    run_axis(p, s, yaw, 3, 0.0, 60.0);
    EXPECT_NEAR(yaw.position, 0.2 / (p.rate_yaw_p * p.angle_yaw_p * 4.0), 1e-6);
  }
  {
    // surge with VELXY_I = 0: F = F- atan(VELXY_P POSXY_P e / g) / (pi / 4) = d, so
    // e = g tan(pi d / (4 F-)) / (VELXY_P POSXY_P) (the sqrt controller is linear below 1 m).
    ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(30.0));
    p.velocity_xy_i = 0.0;
    ArduSubPidState s = ardusub_pid_reset();
    Axis surge{10.0, 5.0, 2.0};
    run_axis(p, s, surge, 0, 0.0, 120.0);
    EXPECT_NEAR(surge.position, kGravity * std::tan(std::numbers::pi * 2.0 / (4.0 * 30.0)), 1e-5);
  }
}

// The heading rotates the earth-frame demand into the body: facing east (psi = pi / 2), an
// error to the east (+y) asks for forward thrust only.
TEST(ArduSubPidSteadyState, EarthFrameDemandIsRotatedIntoTheBody) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(30.0));
  ArduSubPidState s = ardusub_pid_reset();
  ArduSubPidInputs in = at_rest();
  in.measured_eta[3] = std::numbers::pi / 2.0;
  in.reference.value[3] = std::numbers::pi / 2.0;
  in.reference.value[1] = 0.1;
  const ArduSubPidOutput out = ardusub_pid_update(p, s, in, p.period);
  EXPECT_GT(out.normalized[0], 0.0);
  EXPECT_NEAR(out.normalized[1], 0.0, 1e-15);
  // a = VELXY_P POSXY_P 0.1 + the integrator's first step VELXY_I 0.1 dt (update_i runs
  // before the output) forward: forward = atan(a / g) / (pi / 4).
  const double a = 0.1 + p.velocity_xy_i * 0.1 * p.period;
  EXPECT_NEAR(out.normalized[0], std::atan(a / kGravity) / (std::numbers::pi / 4.0), 1e-15);
  EXPECT_NEAR(out.tau[0], 40.0 * out.normalized[0], 1e-13);
}

// A heading error beyond 45 deg asks for the rate of 45 deg (thrust_heading_rotation_angles):
// min(inverse_sqrt_controller(1 / 0.18, 6, 2.09), 45 deg) = 45 deg with the Sub defaults.
TEST(ArduSubPidSteadyState, HeadingErrorIsLimitedToFortyFiveDegrees) {
  const ArduSubPidParameters p = scaled(Vec4::Ones(), Vec4::Ones());
  EXPECT_GT(inverse_sqrt_controller(1.0 / p.rate_yaw_p, p.angle_yaw_p, p.yaw_acceleration_max),
            std::numbers::pi / 4.0);
  const double limited =
      sqrt_controller(std::numbers::pi / 4.0, p.angle_yaw_p, p.yaw_acceleration_max, p.period);
  for (const double error : {std::numbers::pi / 2.0, 3.0, -2.0}) {
    ArduSubPidState s = ardusub_pid_reset();
    ArduSubPidInputs in = at_rest();
    in.reference.value[3] = error;
    const ArduSubPidOutput out = ardusub_pid_update(p, s, in, p.period);
    EXPECT_DOUBLE_EQ(out.velocity_target[3], std::copysign(limited, error)) << error;
  }
  ArduSubPidState s = ardusub_pid_reset();
  ArduSubPidInputs in = at_rest();
  in.reference.value[3] = 0.5;
  EXPECT_DOUBLE_EQ(ardusub_pid_update(p, s, in, p.period).velocity_target[3],
                   sqrt_controller(0.5, p.angle_yaw_p, p.yaw_acceleration_max, p.period));
}

// The lean-angle limit g tan(45 deg) = g on the acceleration demand keeps the part across the
// feed-forward velocity first (limit_accel_xy): moving along +x, a demand (2g, 0.6g) becomes
// (0.8g, 0.6g); without a feed-forward velocity it is scaled along its own direction.
TEST(ArduSubPidSteadyState, LeanLimitKeepsTheAcrossTrackDemandFirst) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(40.0));
  for (const double speed : {0.0, 0.5}) {
    ArduSubPidState s = ardusub_pid_reset();
    ArduSubPidInputs in = at_rest();
    // The acceleration feed-forward is the demand (zero errors: the velocity feed-forward
    // is also the measured velocity).
    in.reference.rate[0] = speed;
    in.velocity[0] = speed;
    in.reference.acceleration[0] = 2.0 * kGravity;
    in.reference.acceleration[1] = 0.6 * kGravity;
    const ArduSubPidOutput out = ardusub_pid_update(p, s, in, p.period);
    const Eigen::Vector2d a(out.acceleration_target[0], out.acceleration_target[1]);
    EXPECT_NEAR(a.norm(), kGravity, 1e-12) << speed;
    if (speed > 0.0) {
      EXPECT_NEAR(a[0], 0.8 * kGravity, 1e-12);
      EXPECT_NEAR(a[1], 0.6 * kGravity, 1e-12);
    } else {
      EXPECT_NEAR(a[1] / a[0], 0.3, 1e-12);
    }
    EXPECT_GT(s.limit_xy.norm(), 0.0);
  }
}

// A body-frame velocity estimate and its earth-frame rotation J(psi) nu give the same output.
TEST(ArduSubPidSteadyState, BodyAndEarthFrameVelocityAgree) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(30.0));
  ArduSubPidState body_state = ardusub_pid_reset();
  ArduSubPidState earth_state = ardusub_pid_reset();
  for (int k = 0; k < 200; ++k) {
    const double psi = 0.3 + 0.002 * k;
    ArduSubPidInputs body = at_rest();
    body.measured_eta = Vec4(0.1, -0.2, 0.3, psi);
    body.velocity = Vec4(0.2, -0.1, 0.05, 0.01);
    body.reference.value = Vec4(0.0, 0.1, 0.2, 0.5);
    ArduSubPidInputs earth = body;
    earth.velocity_frame = VelocityFrame::earth;
    const double c = std::cos(psi);
    const double sn = std::sin(psi);
    earth.velocity = Vec4(c * 0.2 + sn * 0.1, sn * 0.2 - c * 0.1, 0.05, 0.01);
    const ArduSubPidOutput a = ardusub_pid_update(p, body_state, body, p.period);
    const ArduSubPidOutput b = ardusub_pid_update(p, earth_state, earth, p.period);
    ASSERT_LT((a.tau - b.tau).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
}

// --- anti-windup ------------------------------------------------------------------------------

// The same for heave: the throttle at its limit holds the acceleration integrator.
TEST(ArduSubPidAntiWindup, SaturatedHeaveIntegratorDoesNotGrow) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(20.0), Vec4::Constant(20.0));
  ArduSubPidState s = ardusub_pid_reset();
  Axis heave{12.0, 8.0, 30.0};  // 30 N down, 20 N up at most
  ArduSubPidOutput out;
  int limited_steps = 0;
  for (int k = 0; k < 20 * 400; ++k) {
    ArduSubPidInputs in = at_rest();
    in.measured_eta[2] = heave.position;
    in.velocity[2] = heave.velocity;
    in.acceleration_z = heave.acceleration(out.tau[2]);
    const bool was_limited = s.output_limit[2] != 0.0;
    const double before = s.acceleration_z_integrator;
    out = ardusub_pid_update(p, s, in, p.period);
    if (was_limited) {
      ++limited_steps;
      ASSERT_LE(std::abs(s.acceleration_z_integrator), std::abs(before) + 1e-12) << k;
    }
    heave.advance(out.tau[2], p.period);
  }
  EXPECT_GT(limited_steps, 19 * 400);
  EXPECT_DOUBLE_EQ(out.normalized[2], -1.0);
  EXPECT_DOUBLE_EQ(out.tau[2], -20.0);
  // Recovery when the disturbance goes, from the same plant state: with the integrator carried
  // out of saturation (a), with a fresh controller (b), and with the integrator wound up to
  // -IMAX as it would be without anti-windup (c). The carried integrator acts like a held
  // force 0.002 I F-, whose P-only offset is 0.002 |I| / 2.4 (POnlyLoopsLeaveTheAnalyticOffset):
  // (a) overshoots (b) by at most that.
  heave.disturbance = 0.0;
  const auto recover = [&](ArduSubPidState state, ArduSubPidOutput last) {
    Axis plant = heave;
    double overshoot = 0.0;
    for (int k = 0; k < 60 * 400; ++k) {
      ArduSubPidInputs in = at_rest();
      in.measured_eta[2] = plant.position;
      in.velocity[2] = plant.velocity;
      in.acceleration_z = plant.acceleration(last.tau[2]);
      last = ardusub_pid_update(p, state, in, p.period);
      plant.advance(last.tau[2], p.period);
      overshoot = std::max(overshoot, -plant.position);
    }
    EXPECT_NEAR(plant.position, 0.0, 1e-4);
    return overshoot;
  };
  const double carried = recover(s, out);
  const double fresh = recover(ardusub_pid_reset(), out);
  ArduSubPidState wound = s;
  wound.acceleration_z_integrator = -p.acceleration_z_imax;
  const double windup = recover(wound, out);
  const double bound = fresh + 0.002 * std::abs(s.acceleration_z_integrator) / 2.4;
  EXPECT_LE(carried, bound);
  EXPECT_GT(windup, bound);
}

// Surge pushed by more than the thrusters give (60 N > 40 N): the acceleration demand reaches
// the lean-angle limit g tan(45 deg), forward sits at -1, and while it does the velocity
// integrator does not lengthen (AC_PID_2D::update_i with the limit vector).
TEST(ArduSubPidAntiWindup, SaturatedSurgeIntegratorDoesNotLengthen) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(40.0), Vec4::Constant(40.0));
  ArduSubPidState s = ardusub_pid_reset();
  Axis surge{10.0, 5.0, 60.0};
  ArduSubPidOutput out;
  int limited_steps = 0;
  for (int k = 0; k < 20 * 400; ++k) {
    ArduSubPidInputs in = at_rest();
    in.measured_eta[0] = surge.position;
    in.velocity[0] = surge.velocity;
    const bool was_limited = s.limit_xy.norm() > 0.0;
    const double before = s.velocity_xy_integrator.norm();
    out = ardusub_pid_update(p, s, in, p.period);
    if (was_limited) {
      ++limited_steps;
      ASSERT_LE(s.velocity_xy_integrator.norm(), before + 1e-12) << k;
    }
    surge.advance(out.tau[0], p.period);
  }
  EXPECT_GT(limited_steps, 15 * 400);
  EXPECT_NEAR(out.normalized[0], -1.0, 1e-12);
  EXPECT_LT(s.velocity_xy_integrator.norm(), p.velocity_xy_imax);
}

// --- on a vehicle ------------------------------------------------------------------------------

// The Section IV experiment of `scenario` (e.g. scenarios/bluerov2_heavy.yaml: eta_d = 0.1
// sin(0.1 pi t), d = 0.1 sin(0.2 pi t), from eta = -0.2) with the PID at 400 Hz on the true
// position and velocity (the `ideal` estimator), its tau allocated by the scenario's
// allocation and held over the period, the plant integrated at 0.25 ms (10 RK4 steps per
// period). Returns the RMS tracking error per DOF over [t_settle, t_end].
Vec4 tracking_rms(const std::string& scenario, double t_end, double t_settle) {
  const Scenario loaded = load_scenario(std::string(ROVSMC_SOURCE_DIR) + "/" + scenario);
  const ClosedLoopParameters& loop = loaded.loop;
  const Thrusters thrusters(loop.thrusters);
  ArduSubPidParameters p;
  set_ardusub_output_scale(thrusters, p);
  validate(p);
  const int substeps = 10;
  Plant plant(loop, loaded.initial, p.period / substeps);
  const SineSignal reference(loop.reference);
  ArduSubPidState s = ardusub_pid_reset();
  Vec4 sum = Vec4::Zero();
  long count = 0;
  const long periods = std::lround(t_end / p.period);
  for (long k = 0; k < periods; ++k) {
    const double t = plant.time();
    ArduSubPidInputs in;
    in.measured_eta = plant.state().eta();
    in.velocity = plant.state().nu();
    in.reference = reference.sample(t);
    const ArduSubPidOutput out = ardusub_pid_update(p, s, in, p.period);
    EXPECT_EQ(out.flags, 0u);
    plant.steps(thrusters.allocate(out.tau), substeps);
    if (plant.time() > t_settle) {
      const Vec4 error = plant.state().eta() - reference.value(plant.time());
      sum += error.cwiseProduct(error);
      ++count;
    }
  }
  return (sum / static_cast<double>(count)).cwiseSqrt();
}

// ArduSub's defaults hold it: after 10 s, the RMS error of each DOF is below a fifth of the
// reference's 0.1 amplitude (measured: 14.5, 5.9, 1.7 mm, 1.9 mrad; docs/baselines.md).
TEST(ArduSubPidOnAVehicle, HoldsTheHeavyOnThePaperReference) {
  const Vec4 rms = tracking_rms("scenarios/bluerov2_heavy.yaml", 50.0, 10.0);
  for (int i = 0; i < kDof; ++i) EXPECT_LT(rms[i], 0.02) << i;
}

// ArduSub's output does not know the mass: a demand of 1 g is full thrust. POLARIS (5.1 kg,
// thrusters of 1.6 N forward) then gets a small fraction of the loop gain the Sub defaults
// assume, and with them does not hold the reference (measured: RMS 136, 121, 94 mm, 83 mrad,
// errors of the order of the 0.1 amplitude): the reason issue 25 asks for gains tuned for it.
// Asserted so that the fact is re-measured when the scaling or the defaults change.
TEST(ArduSubPidOnAVehicle, SubDefaultsDoNotHoldPolaris) {
  const Vec4 rms = tracking_rms("scenarios/paper.yaml", 50.0, 10.0);
  for (int i = 0; i < 3; ++i) EXPECT_GT(rms[i], 0.05) << i;
  EXPECT_TRUE(rms.allFinite());
}

// --- bad inputs -------------------------------------------------------------------------------

TEST(ArduSubPidFailSafe, EveryBadValueGivesAFiniteBoundedOutputAndRecovers) {
  const Vec4 positive(40.0, 35.0, 20.0, 5.0);
  const Vec4 negative(30.0, 35.0, 25.0, 6.0);
  const ArduSubPidParameters p = scaled(positive, negative);
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), 1e300, -1e300};
  const auto sane = [](int k) {
    ArduSubPidInputs in;
    const double t = k * 0.0025;
    in.measured_eta = Vec4(0.1 * std::sin(t), 0.05, 0.2, 0.1);
    in.velocity = Vec4(0.1 * std::cos(t), 0.0, 0.0, 0.0);
    in.reference.value = Vec4(0.0, 0.1, 0.3, 0.0);
    in.reference.rate = Vec4(0.01, 0.0, 0.0, 0.02);
    return in;
  };
  const auto within = [&](const ArduSubPidOutput& out) {
    for (int i = 0; i < kDof; ++i) {
      if (!std::isfinite(out.tau[i]) || out.tau[i] > positive[i] || out.tau[i] < -negative[i]) {
        return false;
      }
    }
    return out.normalized.allFinite() && out.velocity_target.allFinite() &&
           out.acceleration_target.allFinite();
  };
  // 16 input components and acceleration_z and dt, each bad value.
  for (int component = 0; component < 18; ++component) {
    for (const double bad : bad_values) {
      ArduSubPidState s = ardusub_pid_reset();
      for (int k = 0; k < 40; ++k) ardusub_pid_update(p, s, sane(k), p.period);
      ArduSubPidInputs in = sane(40);
      double dt = p.period;
      ArduSubPidFlag expected;
      if (component < 4) {
        in.measured_eta[component] = bad;
        expected = ArduSubPidFlag::measurement_held;
      } else if (component < 8) {
        in.velocity[component - 4] = bad;
        expected = ArduSubPidFlag::velocity_zeroed;
      } else if (component < 12) {
        in.reference.value[component - 8] = bad;
        expected = ArduSubPidFlag::reference_held;
      } else if (component < 16) {
        in.reference.rate[component - 12] = bad;
        expected = ArduSubPidFlag::reference_held;
      } else if (component == 16) {
        in.acceleration_z = bad;
        expected = ArduSubPidFlag::velocity_zeroed;
      } else {
        dt = bad;
        expected = ArduSubPidFlag::period_used;
      }
      const ArduSubPidOutput out = ardusub_pid_update(p, s, in, dt);
      ASSERT_TRUE(within(out)) << component << " " << bad;
      ASSERT_TRUE(out.has(expected)) << component << " " << bad;
      const ArduSubPidOutput next = ardusub_pid_update(p, s, sane(41), p.period);
      ASSERT_EQ(next.flags, 0u) << component << " " << bad;
      ASSERT_TRUE(within(next)) << component << " " << bad;
      ASSERT_NE(next.tau.norm(), 0.0);
    }
  }
}

TEST(ArduSubPidFailSafe, AllInputsBadAndACorruptStateStillGiveFiniteOutput) {
  const ArduSubPidParameters p = scaled(Vec4::Constant(10.0), Vec4::Constant(10.0));
  ArduSubPidState s = ardusub_pid_reset();
  ArduSubPidInputs in;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  in.measured_eta.setConstant(nan);
  in.velocity.setConstant(nan);
  in.reference.value.setConstant(nan);
  in.reference.rate.setConstant(nan);
  in.reference.acceleration.setConstant(nan);
  in.acceleration_z = nan;
  ArduSubPidOutput out = ardusub_pid_update(p, s, in, nan);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_EQ(out.tau, Vec4::Zero());  // nothing known: hold where it is, at rest
  s.yaw_rate_integrator = nan;
  s.velocity_xy_error[1] = std::numeric_limits<double>::infinity();
  out = ardusub_pid_update(p, s, at_rest(), p.period);
  EXPECT_TRUE(out.has(ArduSubPidFlag::state_reset));
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_EQ(s.yaw_rate_integrator, 0.0);
}

// --- scaling and parameters -------------------------------------------------------------------

TEST(ArduSubPidScaling, FullScaleIsTheLayoutsLargestForcePerDof) {
  for (const ThrusterParameters& layout : {ThrusterParameters{}, test::bluerov2_heavy()}) {
    const Thrusters thrusters(layout);
    ArduSubPidParameters p;
    set_ardusub_output_scale(thrusters, p);
    validate(p);
    for (int dof = 0; dof < kDof; ++dof) {
      const DofRange range = dof_range(thrusters, dof);
      EXPECT_EQ(p.full_scale_positive[dof], range.max);
      EXPECT_EQ(p.full_scale_negative[dof], -range.min);
    }
    // A saturating demand on every DOF gives exactly the full scale: surge by an acceleration
    // feed-forward beyond g tan(45 deg), heave by a depth error, yaw by a rate feed-forward.
    ArduSubPidState s = ardusub_pid_reset();
    ArduSubPidInputs in = at_rest();
    in.reference.value = Vec4(0.0, 0.0, 100.0, 0.0);
    in.reference.rate[3] = 100.0;
    in.reference.acceleration[0] = 100.0;
    ArduSubPidOutput out;
    for (int k = 0; k < 800; ++k) out = ardusub_pid_update(p, s, in, p.period);  // 2-Hz throttle
    EXPECT_DOUBLE_EQ(out.tau[2], p.full_scale_positive[2]);
    EXPECT_DOUBLE_EQ(out.tau[3], p.full_scale_positive[3]);
    EXPECT_NEAR(out.tau[0], p.full_scale_positive[0], 1e-12 * p.full_scale_positive[0]);
  }
  ThrusterParameters unsaturated;
  unsaturated.saturate = false;
  ArduSubPidParameters p;
  EXPECT_THROW(set_ardusub_output_scale(Thrusters(unsaturated), p), std::invalid_argument);
}

TEST(ArduSubPidParameters, DefaultsAreArduSubsAndBadValuesAreNamed) {
  const ArduSubPidParameters p;
  EXPECT_FALSE(ardusub_pid_problem(p).has_value());
  EXPECT_DOUBLE_EQ(p.period, 0.0025);
  // (field, ArduSub's default): AC_PosControl.cpp's ArduSub block, AC_AttitudeControl_Sub.h.
  const std::pair<double, double> defaults[] = {
      {p.position_xy_p, 1.0},    {p.velocity_xy_p, 1.0},    {p.velocity_xy_i, 0.5},
      {p.velocity_xy_d, 0.0},    {p.position_z_p, 3.0},     {p.velocity_z_p, 8.0},
      {p.acceleration_z_p, 0.5}, {p.acceleration_z_i, 0.1}, {p.angle_yaw_p, 6.0},
      {p.rate_yaw_p, 0.18},      {p.rate_yaw_i, 0.018},     {p.rate_yaw_target_filter_hz, 5.0}};
  for (const auto& [field, ardusub] : defaults) EXPECT_EQ(field, ardusub);
  EXPECT_NEAR(p.yaw_acceleration_max, 120.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(p.lean_angle_max, 45.0 * std::numbers::pi / 180.0, 1e-15);

  ArduSubPidParameters bad;
  bad.rate_yaw_p = -1.0;
  try {
    validate(bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "ArduSubPidParameters.rate_yaw_p: -1 is out of range; allowed: rate_yaw_p > 0");
  }
  bad = {};
  bad.velocity_xy_error_filter_hz = 300.0;
  ASSERT_TRUE(ardusub_pid_problem(bad).has_value());
  EXPECT_EQ(ardusub_pid_problem(bad)->field, "velocity_xy_error_filter_hz");
  EXPECT_EQ(ardusub_pid_problem(bad)->allowed,
            "0 <= velocity_xy_error_filter_hz < 1 / (2 period) = 200 [Hz]");
  bad = {};
  bad.full_scale_negative[3] = 0.0;
  EXPECT_EQ(ardusub_pid_problem(bad)->field, "full_scale_negative[3]");
  bad = {};
  bad.lean_angle_max = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ardusub_pid_problem(bad)->problem, "nan is not a finite number");
}

}  // namespace
}  // namespace rovsmc
