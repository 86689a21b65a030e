// The sensor in the closed loop: the observer and the controller see only the sensor's output
// (docs/sensors.md), continuous or sampled, and the noise is reproducible from the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {
namespace {

bool same_bits(const ClosedLoopState& a, const ClosedLoopState& b) {
  return std::memcmp(a.x.data(), b.x.data(), sizeof(double) * kStateSize) == 0;
}

SimulationResult run(const SensorParameters& sensor, double rate_hz = 0.0, double duration = 5.0,
                     double settling_time = 1.0) {
  ClosedLoopParameters p;  // Section IV, ANTSMC
  p.sensor = sensor;
  p.sampling.rate_hz = rate_hz;
  SimulationSettings settings;
  settings.duration = duration;
  settings.settling_time = settling_time;
  return simulate(ClosedLoop(p), {}, settings, nullptr);
}

TEST(SensorInTheLoop, AnIdealSensorIsThePaperRunBitForBit) {
  SensorParameters ideal;
  ideal.seed = 12345;  // a seed alone changes nothing
  ASSERT_TRUE(ideal.ideal());
  EXPECT_TRUE(same_bits(run(ideal).final_state, run(SensorParameters{}).final_state));
  EXPECT_TRUE(same_bits(run(ideal, 100.0).final_state, run(SensorParameters{}, 100.0).final_state));
}

// The controller tracks what it measures: a bias b on x moves the true x to eta_d - b, and
// leaves the other DOF alone. Judged on the true position (the metrics use the plant's eta).
TEST(SensorInTheLoop, TheControllerTracksTheMeasuredPosition) {
  SensorParameters biased;
  biased.bias = Vec4(0.05, 0.0, 0.0, 0.0);
  for (const double rate_hz : {0.0, 100.0}) {
    const SimulationResult r = run(biased, rate_hz, 30.0, 20.0);
    ASSERT_TRUE(r.ok) << rate_hz;
    const Vec4 rms = r.metrics.tracking_rms;
    EXPECT_NEAR(rms[0], 0.05, 0.005) << "rate " << rate_hz;
    for (int i = 1; i < kDof; ++i) EXPECT_LT(rms[i], 0.01) << "DOF " << i << ", rate " << rate_hz;
    // eta_hat follows the measurement: x_hat - x -> b.
    EXPECT_NEAR(r.final_state.eta_hat()[0] - r.final_state.eta()[0], 0.05, 0.005);
  }
}

TEST(SensorInTheLoop, NoiseIsReproducibleFromTheSeed) {
  SensorParameters noisy;
  noisy.noise_std = Vec4::Constant(0.001);
  noisy.quantization = Vec4::Constant(0.0005);
  noisy.rate_hz = 50.0;
  noisy.latency = 0.02;
  for (const double rate_hz : {0.0, 100.0}) {
    const SimulationResult a = run(noisy, rate_hz);
    const SimulationResult b = run(noisy, rate_hz);
    ASSERT_TRUE(a.ok);
    EXPECT_TRUE(same_bits(a.final_state, b.final_state)) << rate_hz;
    SensorParameters other = noisy;
    other.seed = 2;
    EXPECT_FALSE(same_bits(a.final_state, run(other, rate_hz).final_state)) << rate_hz;
    EXPECT_FALSE(same_bits(a.final_state, run(SensorParameters{}, rate_hz).final_state));
  }
}

// The observer sees the position L seconds late: at T its estimate is near the true position
// of T - L, not of T. (Judged where the reference moves fastest, T = 20 s: eta moves 3.1 mm in
// L = 0.1 s, the observer's own error is below 1 mm. A run to T - L follows the same
// trajectory up to there, bit for bit.) Latency does not simply worsen tracking: the lag it
// adds can cancel part of the loop's own phase lag, so tracking is not the test.
TEST(SensorInTheLoop, TheObserverSeesThePositionLate) {
  SensorParameters late;
  late.latency = 0.1;
  const SimulationResult at_t = run(late, 0.0, 20.0, 10.0);
  const SimulationResult at_t_minus_l = run(late, 0.0, 19.9, 10.0);
  ASSERT_TRUE(at_t.ok);
  ASSERT_TRUE(at_t_minus_l.ok);
  const Vec4 eta_hat = at_t.final_state.eta_hat();
  for (int i = 0; i < kDof; ++i) {
    const double to_late = std::abs(eta_hat[i] - at_t_minus_l.final_state.eta()[i]);
    const double to_now = std::abs(eta_hat[i] - at_t.final_state.eta()[i]);
    EXPECT_LT(to_late, 0.5 * to_now) << "DOF " << i;
    EXPECT_GT(to_now, 0.002) << "DOF " << i;
  }
}

}  // namespace
}  // namespace rovsmc
