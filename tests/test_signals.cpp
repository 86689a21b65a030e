// Reference and disturbance signals: offset + amplitude sin(2 pi f t + phase) per DOF, with
// analytic first and second derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rovsmc/signals.hpp"

namespace rovsmc {
namespace {

constexpr double kPi = std::numbers::pi;

SineParameters mixed_parameters() {
  SineParameters p;
  p.amplitude = Vec4(0.1, 2.0, -0.5, 0.3);
  p.frequency_hz = Vec4(0.05, 1.3, 0.2, 3.0);
  p.phase = Vec4(0.0, 0.4, -1.2, kPi / 2);
  p.offset = Vec4(0.0, -1.0, 0.25, 3.0);
  return p;
}

TEST(SineSignal, ValueRateAndAccelerationMatchTheAnalyticForm) {
  const SineParameters p = mixed_parameters();
  const SineSignal signal(p);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.037 * k;
    const SignalSample sample = signal.sample(t);
    for (int i = 0; i < 4; ++i) {
      const double w = 2.0 * kPi * p.frequency_hz[i];
      const double angle = w * t + p.phase[i];
      const double a = p.amplitude[i];
      EXPECT_NEAR(sample.value[i], p.offset[i] + a * std::sin(angle), 1e-14) << i << " " << t;
      EXPECT_NEAR(sample.rate[i], a * w * std::cos(angle), 1e-13) << i << " " << t;
      EXPECT_NEAR(sample.acceleration[i], -a * w * w * std::sin(angle), 1e-12) << i << " " << t;
    }
    // value() and sample().value agree.
    EXPECT_LE((signal.value(t) - sample.value).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(SineSignal, DerivativesMatchFiniteDifferences) {
  const SineSignal signal(mixed_parameters());
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.091 * k + 0.01;
    const SignalSample sample = signal.sample(t);
    // Central differences of the value and of the rate, h = 1e-5: truncation A w^3 h^2 / 6 <=
    // 4e-8 and A w^4 h^2 / 6 <= 7e-7 (A = 0.3, w = 6 pi), rounding ~ 1e-14 / 1e-5.
    const double h = 1e-5;
    const Vec4 rate_fd = (signal.value(t + h) - signal.value(t - h)) / (2.0 * h);
    const Vec4 accel_fd = (signal.sample(t + h).rate - signal.sample(t - h).rate) / (2.0 * h);
    EXPECT_LE((sample.rate - rate_fd).cwiseAbs().maxCoeff(), 1e-7) << t;
    EXPECT_LE((sample.acceleration - accel_fd).cwiseAbs().maxCoeff(), 1e-6) << t;
    // Second difference of the value, h2 = 1e-4: truncation w^4 A h2^2 / 12 <= 4e-5, rounding
    // (the sine's argument reaches 170 rad, so values carry ~1e-14) / h2^2 = 1e-6.
    const double h2 = 1e-4;
    const Vec4 accel_fd2 =
        (signal.value(t + h2) - 2.0 * signal.value(t) + signal.value(t - h2)) / (h2 * h2);
    EXPECT_LE((sample.acceleration - accel_fd2).cwiseAbs().maxCoeff(), 1e-4) << t;
  }
}

TEST(SineSignal, PhaseAndOffset) {
  SineParameters p;
  p.amplitude = Vec4::Constant(2.0);
  p.frequency_hz = Vec4::Constant(0.5);
  p.phase = Vec4(0.0, kPi / 2, kPi, -kPi / 2);
  p.offset = Vec4(1.0, -1.0, 0.5, 0.0);
  const SineSignal signal(p);
  const SignalSample at0 = signal.sample(0.0);
  EXPECT_NEAR(at0.value[0], 1.0, 1e-15);         // 1 + 2 sin 0
  EXPECT_NEAR(at0.value[1], -1.0 + 2.0, 1e-15);  // -1 + 2 sin(pi/2)
  EXPECT_NEAR(at0.value[2], 0.5, 1e-15);         // 0.5 + 2 sin(pi)
  EXPECT_NEAR(at0.value[3], -2.0, 1e-15);        // 2 sin(-pi/2)
  const double w = kPi;                          // 2 pi 0.5 Hz
  EXPECT_NEAR(at0.rate[0], 2.0 * w, 1e-14);
  EXPECT_NEAR(at0.rate[1], 0.0, 1e-14);
  EXPECT_NEAR(at0.rate[2], -2.0 * w, 1e-14);
  EXPECT_NEAR(at0.acceleration[3], 2.0 * w * w, 1e-13);
  // A quarter period later (0.5 s), the phase has advanced by pi/2.
  const SignalSample later = signal.sample(0.5);
  EXPECT_NEAR(later.value[0], 1.0 + 2.0, 1e-14);
  EXPECT_NEAR(later.value[1], -1.0, 1e-14);
  // The offset does not enter the derivatives.
  SineParameters q = p;
  q.offset = Vec4::Constant(100.0);
  const SignalSample shifted = SineSignal(q).sample(0.3);
  const SignalSample base = signal.sample(0.3);
  EXPECT_EQ(shifted.rate, base.rate);
  EXPECT_EQ(shifted.acceleration, base.acceleration);
}

TEST(SineSignal, ZeroAmplitudeIsConstant) {
  SineParameters p;
  p.amplitude = Vec4::Zero();
  p.frequency_hz = Vec4(0.1, 1.0, 10.0, 0.0);
  p.phase = Vec4(0.3, 0.0, 1.0, 2.0);
  p.offset = Vec4(-0.2, 0.0, 0.7, 3.0);
  const SineSignal signal(p);
  for (const double t : {0.0, 0.1, 1.7, 49.9}) {
    const SignalSample s = signal.sample(t);
    EXPECT_EQ(s.value, p.offset);
    EXPECT_EQ(s.rate, Vec4::Zero());
    EXPECT_EQ(s.acceleration, Vec4::Zero());
    EXPECT_EQ(signal.value(t), p.offset);
  }
}

TEST(SineSignal, ZeroFrequencyIsConstant) {
  SineParameters p;
  p.amplitude = Vec4::Constant(0.5);
  p.frequency_hz = Vec4::Zero();
  p.phase = Vec4(0.0, kPi / 6, -kPi / 2, 1.0);
  p.offset = Vec4::Constant(1.0);
  const SineSignal signal(p);
  const SignalSample first = signal.sample(0.0);
  for (const double t : {0.5, 3.0, 40.0}) {
    const SignalSample s = signal.sample(t);
    EXPECT_EQ(s.value, first.value);
    EXPECT_EQ(s.rate, Vec4::Zero());
    EXPECT_EQ(s.acceleration, Vec4::Zero());
  }
  EXPECT_NEAR(first.value[1], 1.25, 1e-15);
}

TEST(SineSignal, DefaultIsZero) {
  const SineSignal signal;
  const SignalSample s = signal.sample(1.234);
  EXPECT_EQ(s.value, Vec4::Zero());
  EXPECT_EQ(s.rate, Vec4::Zero());
  EXPECT_EQ(s.acceleration, Vec4::Zero());
}

TEST(SineSignal, SectionFourReference) {
  // eta_d = 0.1 sin(0.1 pi t): 0.05 Hz.
  SineParameters p;
  p.amplitude = Vec4::Constant(0.1);
  p.frequency_hz = Vec4::Constant(0.05);
  const SineSignal reference(p);
  const SignalSample s = reference.sample(5.0);  // 0.1 pi 5 = pi/2
  EXPECT_NEAR(s.value[0], 0.1, 1e-15);
  EXPECT_NEAR(s.rate[0], 0.0, 1e-15);
  EXPECT_NEAR(s.acceleration[0], -0.1 * (0.1 * kPi) * (0.1 * kPi), 1e-15);
}

}  // namespace
}  // namespace rovsmc
