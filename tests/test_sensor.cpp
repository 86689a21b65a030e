// The position sensor: the ideal sensor is the identity, bias and quantization are exact, the
// noise is a pure function of (seed, sample, DOF) with the stated mean and deviation, samples
// are held at rate_hz and delivered exactly `latency` later, and bad parameters are refused
// with the field, the value and the allowed range. (Its step allocating nothing is checked in
// test_realtime.cpp, where the counting operator new lives.)
#include "rovsmc/sensor.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rovsmc {
namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

testing::AssertionResult bitwise_equal(const Vec4& a, const Vec4& b) {
  for (int i = 0; i < kDof; ++i) {
    if (!same_bits(a[i], b[i])) {
      return testing::AssertionFailure()
             << "DOF " << i << ": " << a[i] << " vs " << b[i] << " (not the same bits)";
    }
  }
  return testing::AssertionSuccess();
}

// A true position that differs at every step (so a held or late value is recognisable).
Vec4 eta_at(std::int64_t k) {
  const double t = static_cast<double>(k);
  return Vec4(0.001 * t, -0.002 * t, std::sin(0.01 * t), 1.0 + 0.5 * std::cos(0.003 * t));
}

std::string error_of(const SensorParameters& p, double step) {
  try {
    const PositionSensor sensor(p, step);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

constexpr double kStep = 2e-4;  // Section IV's plant step [s]

// ---------------------------------------------------------------------------------------------
// The ideal sensor.

TEST(Sensor, DefaultIsIdeal) {
  EXPECT_TRUE(SensorParameters{}.ideal());
  const auto changed = [](const std::function<void(SensorParameters&)>& edit) {
    SensorParameters p;
    edit(p);
    return p.ideal();
  };
  EXPECT_FALSE(changed([](SensorParameters& p) { p.noise_std[2] = 0.01; }));
  EXPECT_FALSE(changed([](SensorParameters& p) { p.bias[3] = -0.1; }));
  EXPECT_FALSE(changed([](SensorParameters& p) { p.quantization[0] = 0.01; }));
  EXPECT_FALSE(changed([](SensorParameters& p) { p.rate_hz = 10; }));
  EXPECT_FALSE(changed([](SensorParameters& p) { p.latency = 0.1; }));
  EXPECT_TRUE(changed([](SensorParameters& p) { p.seed = 99; }));  // a seed without noise
}

TEST(Sensor, IdealReturnsTheTrueEtaBitForBit) {
  PositionSensor sensor(SensorParameters{}, kStep);
  EXPECT_EQ(sensor.timing().period_steps, 1);
  EXPECT_EQ(sensor.timing().latency_steps, 0);
  for (std::int64_t k = 0; k < 2000; ++k) {
    Vec4 eta = eta_at(k);
    if (k % 7 == 0) eta[1] = -0.0;  // -0 stays -0: nothing is added to it
    if (k % 11 == 0) eta[3] = 1e-310;
    sensor.step(k, eta);
    ASSERT_TRUE(bitwise_equal(sensor.measurement(), eta)) << "step " << k;
    ASSERT_EQ(sensor.delivered_sample(), k);
  }
}

TEST(Sensor, MeasurementIsZeroBeforeTheFirstStepAndAfterReset) {
  SensorParameters p;
  p.bias = Vec4::Constant(0.5);
  PositionSensor sensor(p, kStep);
  EXPECT_EQ(sensor.measurement(), Vec4::Zero());
  EXPECT_EQ(sensor.delivered_sample(), -1);
  sensor.step(0, eta_at(0));
  EXPECT_EQ(sensor.measurement(), Vec4(eta_at(0) + p.bias));
  sensor.reset();
  EXPECT_EQ(sensor.measurement(), Vec4::Zero());
  EXPECT_EQ(sensor.delivered_sample(), -1);
}

// ---------------------------------------------------------------------------------------------
// Bias and quantization.

TEST(Sensor, BiasIsAddedExactly) {
  SensorParameters p;
  p.bias = Vec4(0.1, -0.2, 0.05, 0.0);
  PositionSensor sensor(p, kStep);
  for (std::int64_t k = 0; k < 100; ++k) {
    sensor.step(k, eta_at(k));
    const Vec4 expected(eta_at(k)[0] + 0.1, eta_at(k)[1] - 0.2, eta_at(k)[2] + 0.05, eta_at(k)[3]);
    ASSERT_TRUE(bitwise_equal(sensor.measurement(), expected)) << "step " << k;
  }
}

TEST(Sensor, QuantizationRoundsToTheNearestStepTiesAwayFromZero) {
  SensorParameters p;
  p.quantization = Vec4(0.5, 0.25, 0.0, 1.0);  // binary fractions: every result exact
  const PositionSensor sensor(p, kStep);
  // x: 0.25 is a tie on the 0.5 grid, rounded away from zero; 0.24 rounds to 0.
  EXPECT_EQ(sensor.reading(0, Vec4(0.25, 0.1, 0.123, 2.5)), Vec4(0.5, 0.0, 0.123, 3.0));
  EXPECT_EQ(sensor.reading(0, Vec4(-0.25, -0.125, -0.123, -2.5)), Vec4(-0.5, -0.25, -0.123, -3.0));
  EXPECT_EQ(sensor.reading(0, Vec4(0.24, 0.126, 7.0, 0.49)), Vec4(0.0, 0.25, 7.0, 0.0));
  EXPECT_EQ(sensor.reading(0, Vec4(0.75, 0.374, 0.0, 1.5)), Vec4(1.0, 0.25, 0.0, 2.0));
}

TEST(Sensor, QuantizationAppliesAfterBias) {
  SensorParameters p;
  p.bias = Vec4::Constant(0.2);
  p.quantization = Vec4::Constant(0.5);
  const PositionSensor sensor(p, kStep);
  // 0.1 + 0.2 = 0.3 -> 0.5 (bias first); quantizing first would give 0 + 0.2.
  EXPECT_EQ(sensor.reading(0, Vec4::Constant(0.1)), Vec4::Constant(0.5));
  // A general step: q round((eta + b) / q).
  p.quantization = Vec4(0.01, 0.003, 0.1, 1e-3);
  const PositionSensor fine(p, kStep);
  for (std::int64_t k = 0; k < 200; ++k) {
    const Vec4 eta = eta_at(k);
    Vec4 expected;
    for (int i = 0; i < kDof; ++i) {
      expected[i] = p.quantization[i] * std::round((eta[i] + 0.2) / p.quantization[i]);
    }
    ASSERT_TRUE(bitwise_equal(fine.reading(k, eta), expected)) << "step " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Noise.

SensorParameters noisy(std::uint64_t seed) {
  SensorParameters p;
  p.noise_std = Vec4(0.01, 0.02, 0.5, 1.0);
  p.seed = seed;
  return p;
}

TEST(Sensor, NoiseIsReproducibleFromTheSeed) {
  PositionSensor a(noisy(7), kStep), b(noisy(7), kStep), c(noisy(8), kStep);
  int differing = 0;
  constexpr int kSteps = 1000;
  for (std::int64_t k = 0; k < kSteps; ++k) {
    a.step(k, eta_at(k));
    b.step(k, eta_at(k));
    c.step(k, eta_at(k));
    ASSERT_TRUE(bitwise_equal(a.measurement(), b.measurement())) << "step " << k;
    for (int i = 0; i < kDof; ++i) differing += a.measurement()[i] != c.measurement()[i];
  }
  EXPECT_EQ(differing, kDof * kSteps);
  // After reset the same sequence again.
  a.reset();
  for (std::int64_t k = 0; k < 100; ++k) {
    a.step(k, eta_at(k));
    ASSERT_TRUE(bitwise_equal(a.measurement(), b.reading(k, eta_at(k)))) << "step " << k;
  }
}

TEST(Sensor, SampleJReadsTheSameWhateverTheStepAndTheTrajectory) {
  // 10 Hz on a 1-ms grid and on a 0.2-ms grid: the j-th sample has the same noise.
  SensorParameters p = noisy(3);
  p.rate_hz = 10;
  PositionSensor coarse(p, 1e-3), fine(p, kStep);
  ASSERT_EQ(coarse.timing().period_steps, 100);
  ASSERT_EQ(fine.timing().period_steps, 500);
  for (std::int64_t j = 0; j < 50; ++j) {
    for (std::int64_t k = 100 * j; k < 100 * (j + 1); ++k) coarse.step(k, Vec4::Zero());
    for (std::int64_t k = 500 * j; k < 500 * (j + 1); ++k) fine.step(k, Vec4::Zero());
    ASSERT_EQ(coarse.delivered_sample(), j);
    ASSERT_TRUE(bitwise_equal(coarse.measurement(), fine.measurement())) << "sample " << j;
  }
  // The noise does not depend on the true position: eta + n_j for any eta (to rounding: the
  // compiler may fuse eta + noise_std n_j into one multiply-add).
  const Vec4 eta(1.0, -2.0, 3.0, 0.5);
  for (std::int64_t j = 0; j < 100; ++j) {
    const Vec4 noise = coarse.reading(j, Vec4::Zero());
    const Vec4 m = coarse.reading(j, eta);
    for (int i = 0; i < kDof; ++i) ASSERT_NEAR(m[i], eta[i] + noise[i], 4e-15) << "sample " << j;
  }
}

TEST(Sensor, NoiseHasZeroMeanAndTheGivenDeviation) {
  // N = 100000 samples per DOF. Bounds at 5 standard errors of each estimate for a normal:
  // mean: 5 sigma / sqrt(N) = 0.0158 sigma; standard deviation: 5 sigma / sqrt(2 N) = 0.0112
  // sigma; P(|n| > 2 sigma) = 0.0455 within 5 sqrt(p (1 - p) / N) = 0.0033; correlations
  // (between DOF, and of consecutive samples) within 5 / sqrt(N) = 0.0158.
  constexpr int kSamples = 100000;
  const SensorParameters p = noisy(20261216);
  const PositionSensor sensor(p, kStep);
  Vec4 sum = Vec4::Zero(), sum_sq = Vec4::Zero(), sum_lag = Vec4::Zero(), beyond = Vec4::Zero();
  double sum_cross = 0.0;  // DOF 0 with DOF 1
  Vec4 previous = Vec4::Zero();
  for (int j = 0; j < kSamples; ++j) {
    const Vec4 n = sensor.reading(j, Vec4::Zero()).cwiseQuotient(p.noise_std);  // ~ N(0, 1)
    sum += n;
    sum_sq += n.cwiseProduct(n);
    sum_lag += n.cwiseProduct(previous);
    sum_cross += n[0] * n[1];
    for (int i = 0; i < kDof; ++i) beyond[i] += std::abs(n[i]) > 2.0 ? 1.0 : 0.0;
    previous = n;
  }
  const double count = kSamples;
  for (int i = 0; i < kDof; ++i) {
    SCOPED_TRACE("DOF " + std::to_string(i));
    const double mean = sum[i] / count;
    EXPECT_NEAR(mean, 0.0, 0.0158);
    EXPECT_NEAR(std::sqrt(sum_sq[i] / count - mean * mean), 1.0, 0.0112);
    EXPECT_NEAR(beyond[i] / count, 0.0455, 0.0033);
    EXPECT_NEAR(sum_lag[i] / count, 0.0, 0.0158);
  }
  EXPECT_NEAR(sum_cross / count, 0.0, 0.0158);
}

// ---------------------------------------------------------------------------------------------
// Timing: sample and hold, latency.

TEST(Sensor, SamplesAndHoldsAtTheRate) {
  SensorParameters p;
  p.rate_hz = 100;  // 10 steps of 1 ms
  PositionSensor sensor(p, 1e-3);
  ASSERT_EQ(sensor.timing().period_steps, 10);
  for (std::int64_t k = 0; k < 1000; ++k) {
    sensor.step(k, eta_at(k));
    ASSERT_EQ(sensor.measurement(), eta_at(k / 10 * 10)) << "step " << k;
    ASSERT_EQ(sensor.delivered_sample(), k / 10);
  }
}

TEST(Sensor, LatencyDelaysByExactlyItsSteps) {
  SensorParameters p;
  p.latency = 0.005;  // 5 steps of 1 ms
  PositionSensor sensor(p, 1e-3);
  ASSERT_EQ(sensor.timing().latency_steps, 5);
  for (std::int64_t k = 0; k < 1000; ++k) {
    sensor.step(k, eta_at(k));
    // Before the first delivery (k < 5): the sample of t = 0.
    ASSERT_EQ(sensor.measurement(), eta_at(k < 5 ? 0 : k - 5)) << "step " << k;
  }
}

TEST(Sensor, RateAndLatencyTogether) {
  // 50 Hz (20 steps of 1 ms) delivered 37 steps (37 ms) late: not a whole period.
  SensorParameters p;
  p.rate_hz = 50;
  p.latency = 0.037;
  p.bias = Vec4::Constant(1.0);
  PositionSensor sensor(p, 1e-3);
  ASSERT_EQ(sensor.timing().period_steps, 20);
  ASSERT_EQ(sensor.timing().latency_steps, 37);
  for (std::int64_t k = 0; k < 2000; ++k) {
    sensor.step(k, eta_at(k));
    const std::int64_t j = k < 37 ? 0 : (k - 37) / 20;  // the latest sample delivered
    ASSERT_EQ(sensor.delivered_sample(), j) << "step " << k;
    ASSERT_EQ(sensor.measurement(), sensor.reading(j, eta_at(20 * j))) << "step " << k;
  }
}

TEST(Sensor, LongestLatencyFitsTheRingBuffer) {
  // A sample every step, delivered kMaxSamplesInFlight - 1 steps later: the ring is full.
  SensorParameters p;
  p.latency = (kMaxSamplesInFlight - 1) * 1e-3;
  PositionSensor sensor(p, 1e-3);
  constexpr std::int64_t kLate = kMaxSamplesInFlight - 1;
  ASSERT_EQ(sensor.timing().latency_steps, kLate);
  for (std::int64_t k = 0; k < 5 * kMaxSamplesInFlight; ++k) {
    sensor.step(k, eta_at(k));
    ASSERT_EQ(sensor.measurement(), eta_at(k < kLate ? 0 : k - kLate)) << "step " << k;
  }
  p.latency = kMaxSamplesInFlight * 1e-3;
  EXPECT_TRUE(contains(error_of(p, 1e-3),
                       "s keeps 1025 samples in flight (sample period 1 "
                       "steps, step = 0.001)"));
}

TEST(Sensor, TimesWithinTheToleranceRoundToTheGrid) {
  SensorParameters p;
  p.latency = 3 * kStep;          // 0.0006000000000000001
  p.rate_hz = 1.0 / (7 * kStep);  // 714.2857142857143 Hz
  const PositionSensor sensor(p, kStep);
  EXPECT_EQ(sensor.timing().latency_steps, 3);
  EXPECT_EQ(sensor.timing().period_steps, 7);
}

// ---------------------------------------------------------------------------------------------
// Bad parameters.

TEST(Sensor, RejectsBadParametersNamingFieldValueAndRange) {
  const auto error = [](const std::function<void(SensorParameters&)>& edit, double step = kStep) {
    SensorParameters p;
    edit(p);
    return error_of(p, step);
  };
  EXPECT_EQ(error([](SensorParameters& p) { p.noise_std[1] = -0.1; }),
            "sensor.noise_std[1]: -0.1 is out of range; allowed: noise_std >= 0");
  EXPECT_EQ(error([](SensorParameters& p) { p.quantization[3] = -1; }),
            "sensor.quantization[3]: -1 is out of range; allowed: quantization >= 0");
  EXPECT_EQ(error([](SensorParameters& p) { p.bias[0] = std::nan(""); }),
            "sensor.bias[0]: nan is not a finite number; allowed: a finite number");
  EXPECT_EQ(error([](SensorParameters& p) { p.latency = -0.1; }),
            "sensor.latency: -0.1 is out of range; allowed: latency >= 0");
  EXPECT_EQ(error([](SensorParameters& p) { p.rate_hz = -1; }),
            "sensor.rate_hz: -1 is out of range; allowed: rate_hz >= 0 (0: a sample every plant "
            "step)");
  EXPECT_EQ(error([](SensorParameters& p) { p.rate_hz = 300; }),
            "sensor.rate_hz: 300 Hz has a period 1 / rate_hz of 16.6666666667 steps of step = "
            "0.0002, not a whole number; allowed: 0 (a sample every plant step) or 1 / (n step) "
            "for an integer n >= 1 (relative tolerance 1e-9), e.g. 294.117647059 or 312.5");
  EXPECT_EQ(error([](SensorParameters& p) { p.rate_hz = 6000; }),
            "sensor.rate_hz: 6000 is faster than one sample per step = 0.0002 (5000 Hz); "
            "allowed: 0 < rate_hz <= 1 / step, or 0 (a sample every plant step)");
  EXPECT_EQ(error([](SensorParameters& p) { p.latency = 0.00025; }),
            "sensor.latency: 0.00025 is not an integer multiple of step = 0.0002 (1.25 steps); "
            "allowed: an integer multiple of step (relative tolerance 1e-9), e.g. 0.0002 or "
            "0.0004");
  EXPECT_TRUE(contains(error([](SensorParameters& p) { p.latency = 0.3; }),
                       "allowed: latency <= 1023 sample periods = 0.2046 s (a lower rate_hz "
                       "allows a longer latency)"));
  // At 10 Hz, 0.3 s is 3 periods: fine.
  EXPECT_EQ(error([](SensorParameters& p) {
              p.latency = 0.3;
              p.rate_hz = 10;
            }),
            "(no error)");
  EXPECT_EQ(error([](SensorParameters&) {}, 0.0), "step: 0 is out of range; allowed: step > 0");
}

}  // namespace
}  // namespace rovsmc
