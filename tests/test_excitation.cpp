// Excitation signals of open-loop runs (excitation.hpp; issue 27, item 1): each waveform against
// its definition, the PRBS registers' maximal periods, the scenario keys with their errors, and
// an open-loop run whose logged tau and thrust commands are the signals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/excitation.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {
namespace {

ExcitationParameters signal(ExcitationSignal s, double amplitude = 2.0, double start = 1.0,
                            double duration = 7.0) {
  ExcitationParameters p;
  p.signal = s;
  p.amplitude = amplitude;
  p.start_time = start;
  p.duration = duration;
  return p;
}

TEST(Excitation, PulsesAndDoubletsAreTheirPiecewiseConstantShapes) {
  const Excitation step(signal(ExcitationSignal::pulse));
  EXPECT_EQ(step.value(0.999), 0.0);
  EXPECT_EQ(step.value(1.0), 2.0);
  EXPECT_EQ(step.value(7.999), 2.0);
  EXPECT_EQ(step.value(8.0), 0.0);  // [start, start + duration)

  const Excitation doublet(signal(ExcitationSignal::doublet));
  EXPECT_EQ(doublet.value(4.49), 2.0);
  EXPECT_EQ(doublet.value(4.5), -2.0);
  EXPECT_EQ(doublet.value(7.99), -2.0);

  // 3-2-1-1 over 7 s from t = 1: +A on [1, 4), -A on [4, 6), +A on [6, 7), -A on [7, 8).
  const Excitation d3211(signal(ExcitationSignal::doublet_3211));
  const double times[] = {1.0, 3.99, 4.01, 5.99, 6.01, 6.99, 7.01, 7.99, 8.0};
  const double expected[] = {2, 2, -2, -2, 2, 2, -2, -2, 0};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(d3211.value(times[i]), expected[i]) << times[i];
}

TEST(Excitation, ChirpSweepsLinearlyFromLowToHigh) {
  ExcitationParameters p = signal(ExcitationSignal::chirp, 3.0, 2.0, 20.0);
  p.low_hz = 0.1;
  p.high_hz = 2.1;
  const Excitation chirp(p);
  // The phase 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)): the instantaneous frequency, its rate
  // over 2 pi, is f0 + (f1 - f0) tau / T, from f0 at the start to f1 at the end.
  const auto phase = [&](double tau) {
    return 2.0 * std::numbers::pi * (0.1 * tau + 2.0 * tau * tau / 40.0);
  };
  for (double tau : {0.0, 0.37, 5.0, 12.5, 19.9}) {
    EXPECT_NEAR(chirp.value(2.0 + tau), 3.0 * std::sin(phase(tau)), 1e-12) << tau;
  }
  EXPECT_EQ(chirp.value(1.99), 0.0);
  EXPECT_EQ(chirp.value(22.0), 0.0);
}

// A maximal-length register of order n visits every nonzero state: its output repeats after
// exactly 2^n - 1 bits, with 2^(n-1) ones per period. Checked for every order the reader allows.
TEST(Excitation, EveryPrbsRegisterHasTheMaximalPeriod) {
  for (int n = kMinPrbsOrder; n <= kMaxPrbsOrder; ++n) {
    const std::int64_t period = (std::int64_t{1} << n) - 1;
    ExcitationParameters p = signal(ExcitationSignal::prbs, 1.0, 0.0, 3.0 * period);
    p.high_hz = kPrbsBitBandwidth;  // T_b = 1 s
    p.low_hz = 1.0 / static_cast<double>(period);
    ASSERT_EQ(prbs_order(p.low_hz, p.high_hz), n);
    const Excitation prbs(p);
    std::vector<int> bits;
    for (std::int64_t k = 0; k < 2 * period; ++k) {
      const double v = prbs.value(static_cast<double>(k) + 0.5);
      ASSERT_TRUE(v == 1.0 || v == -1.0) << n << " " << k << " " << v;
      bits.push_back(v > 0 ? 1 : 0);
    }
    int ones = 0;
    for (std::int64_t k = 0; k < period; ++k) ones += bits[static_cast<std::size_t>(k)];
    EXPECT_EQ(ones, std::int64_t{1} << (n - 1)) << "order " << n;
    // No shorter period: for each proper divisor d of the period, some bit differs d later.
    for (std::int64_t d = 1; d < period; ++d) {
      if (period % d != 0) continue;
      bool same = true;
      for (std::int64_t k = 0; k < period && same; ++k) {
        same = bits[static_cast<std::size_t>(k)] == bits[static_cast<std::size_t>(k + d)];
      }
      EXPECT_FALSE(same) << "order " << n << " repeats after " << d;
    }
    for (std::int64_t k = 0; k < period; ++k) {
      ASSERT_EQ(bits[static_cast<std::size_t>(k)], bits[static_cast<std::size_t>(k + period)]);
    }
  }
}

TEST(Excitation, PrbsSeedShiftsTheSequenceAndBitTimeFollowsTheBand) {
  ExcitationParameters p = signal(ExcitationSignal::prbs, 1.0, 0.0, 100.0);
  p.low_hz = 0.05;
  p.high_hz = 2.0;
  const Excitation a(p);
  p.seed = 5;
  const Excitation b(p);
  const double bit = kPrbsBitBandwidth / 2.0;
  int differ = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = (k + 0.5) * bit;
    // Constant within a bit.
    EXPECT_EQ(a.value(t), a.value(t - 0.4 * bit));
    differ += a.value(t) != b.value(t);
  }
  EXPECT_GT(differ, 0);
  // 0.443 / 2 s bits, a period of at least 1 / 0.05 = 20 s: order 7 (127 bits, 28.1 s).
  EXPECT_EQ(prbs_order(0.05, 2.0), 7);
}

TEST(Excitation, MultisineHasTheRmsOfItsAmplitudesSine) {
  ExcitationParameters p = signal(ExcitationSignal::multisine, 4.0, 0.0, 100.0);
  p.low_hz = 0.1;
  p.high_hz = 1.0;
  p.components = 10;  // 0.1, 0.2, ..., 1.0 Hz: a common period of 10 s
  const Excitation m(p);
  double sum = 0.0;
  double peak = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double v = m.value(10.0 * k / n);
    sum += v * v;
    peak = std::max(peak, std::abs(v));
  }
  EXPECT_NEAR(std::sqrt(sum / n), 4.0 / std::sqrt(2.0), 1e-9);
  // Schroeder's phases: a crest factor (peak / RMS) well below the sqrt(2 K) of equal phases.
  EXPECT_LT(peak / (4.0 / std::sqrt(2.0)), 2.0);
}

const char* kPolaris = R"(
vehicle: polaris
simulation: {duration: 12, step: 0.001, log_interval: 0.01, settling_time: 1}
disturbance: {amplitude: 0}
)";

Scenario polaris(const std::string& controllers) {
  return parse_scenario(std::string(kPolaris) + controllers, "test.yaml");
}

std::string error_of(const std::string& controllers) {
  try {
    polaris(controllers);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Excitation, ScenarioKeysReadWriteAndReadBack) {
  const Scenario s = polaris(R"(controllers:
  excite:
    preset: open_loop
    tau: [1, 0, 0, 0]
    excitation:
      - {signal: 3211, channel: surge, amplitude: 10, start_time: 1, duration: 7}
      - {signal: chirp, channel: yaw, amplitude: 0.5, duration: 10, low_hz: 0.1, high_hz: 1}
      - {signal: prbs, channel: heave, amplitude: 3, duration: 10, low_hz: 0.1, high_hz: 2, seed: 9}
      - {signal: multisine, channel: sway, amplitude: 2, duration: 10, low_hz: 0.1, high_hz: 1, components: 5}
  thrusters:
    preset: open_loop
    excitation:
      - {signal: pulse, thruster: 3, amplitude: 4, duration: 2}
)");
  ASSERT_EQ(s.controllers.size(), 2u);
  const OpenLoopParameters& o = s.controllers[0].parameters.open_loop;
  ASSERT_EQ(o.excitation_count, 4);
  EXPECT_EQ(o.excitations[0].signal, ExcitationSignal::doublet_3211);
  EXPECT_EQ(o.excitations[2].seed, 9u);
  EXPECT_EQ(o.excitations[3].components, 5);
  EXPECT_FALSE(o.direct_thrust);
  const OpenLoopParameters& d = s.controllers[1].parameters.open_loop;
  EXPECT_TRUE(d.direct_thrust);
  EXPECT_EQ(d.thrust_count, 0);
  EXPECT_EQ(d.excitations[0].thruster, 3);

  const std::string text = to_yaml(s);
  const Scenario again = parse_scenario(text, "written.yaml");
  EXPECT_EQ(to_yaml(again), text);
  EXPECT_NE(text.find("excitation"), std::string::npos);
}

TEST(Excitation, BadExcitationsAreRefusedNamingTheKey) {
  const std::string base = "controllers:\n  x:\n    preset: open_loop\n    excitation:\n      - ";
  const auto expect = [&](const std::string& entry, const std::string& part) {
    const std::string e = error_of(base + entry + "\n");
    EXPECT_NE(e.find(part), std::string::npos) << entry << "\n" << e;
  };
  expect("{signal: square, channel: surge, amplitude: 1, duration: 1}",
         "controllers.x.excitation[0].signal");
  expect("{signal: pulse, channel: surge, amplitude: 1, duration: 1, low_hz: 1}",
         "'low_hz' is a key of signal chirp, prbs and multisine, and this excitation is pulse");
  expect("{signal: pulse, channel: surge, duration: 1}", "excitation[0].amplitude: missing");
  expect("{signal: pulse, channel: surge, amplitude: 1, duration: 0}", "excitation[0].duration");
  expect("{signal: pulse, channel: roll, amplitude: 1, duration: 1}", "excitation[0].channel");
  expect("{signal: pulse, channel: surge, amplitude: 1, duration: 1, thruster: 2}",
         "excitation[0]: both channel and thruster");
  expect("{signal: pulse, amplitude: 1, duration: 1}",
         "excitation[0]: neither channel nor thruster");
  expect("{signal: pulse, thruster: 0, amplitude: 1, duration: 1}", "excitation[0].thruster");
  expect("{signal: pulse, thruster: 6, amplitude: 1, duration: 1}",
         "excitation[0].thruster: thruster 6 of a layout of 5");
  expect("{signal: prbs, channel: surge, amplitude: 1, duration: 1, low_hz: 0.001, high_hz: 10}",
         "needs more than 4095 bits");
  expect("{signal: multisine, channel: surge, amplitude: 1, duration: 1, low_hz: 2, high_hz: 1}",
         "excitation[0].high_hz: 1 is not above low_hz 2");
  expect("{signal: pulse, channel: surge, amplitude: 1, duration: 1, amplitud: 2}", "amplitud");
  expect(
      "{signal: pulse, channel: surge, amplitude: 1, duration: 1}\n      - {signal: pulse, "
      "thruster: 1, amplitude: 1, duration: 1}",
      "excitations on DOF of tau and on thrusters");
  EXPECT_NE(error_of("controllers:\n  x: {preset: antsmc, excitation: []}\n").find("open-loop key"),
            std::string::npos);
}

// The logged tau of an open loop with DOF excitations is tau + the signals, and the commands of
// a thruster excitation are the signal on that thruster (clamped to its limits).
class Rows : public LogSink {
 public:
  struct Row {
    double t;
    Vec4 tau;
    ThrustVector command;
  };
  std::vector<Row> rows;
  void write(const LogRow& r) override {
    rows.push_back({r.t, r.outputs->tau, r.outputs->command});
  }
};

TEST(Excitation, AnOpenLoopRunAppliesTheSignals) {
  const Scenario s = polaris(R"(controllers:
  excite:
    preset: open_loop
    tau: [1, 0, 0, 0]
    excitation:
      - {signal: 3211, channel: surge, amplitude: 10, start_time: 1, duration: 7}
      - {signal: chirp, channel: yaw, amplitude: 0.5, duration: 10, low_hz: 0.1, high_hz: 1}
  thrusters:
    preset: open_loop
    excitation:
      - {signal: doublet, thruster: 3, amplitude: 4, duration: 2}
)");
  const OpenLoopParameters& o = s.controllers[0].parameters.open_loop;
  const Excitation surge(o.excitations[0]);
  const Excitation yaw(o.excitations[1]);
  Rows sink;
  ASSERT_TRUE(
      simulate(ClosedLoop(s.loop_for(s.controllers[0])), s.initial, s.simulation, &sink).ok);
  ASSERT_GT(sink.rows.size(), 1000u);
  for (const Rows::Row& r : sink.rows) {
    EXPECT_EQ(r.tau[0], 1.0 + surge.value(r.t)) << r.t;
    EXPECT_EQ(r.tau[1], 0.0);
    EXPECT_EQ(r.tau[3], yaw.value(r.t)) << r.t;
  }
  Rows direct;
  const ClosedLoop loop(s.loop_for(s.controllers[1]));
  ASSERT_TRUE(simulate(loop, s.initial, s.simulation, &direct).ok);
  const Excitation doublet(s.controllers[1].parameters.open_loop.excitations[0]);
  int clamped = 0;
  for (const Rows::Row& r : direct.rows) {
    ThrustVector wanted = ThrustVector::Zero();
    wanted[2] = doublet.value(r.t);
    // POLARIS's thrusters push back at most 3.2 N: the -4 N half is clamped.
    EXPECT_EQ(r.command, loop.thrusters().clamp(wanted)) << r.t;
    clamped += r.command[2] != wanted[2];
  }
  EXPECT_GT(clamped, 0);
}

}  // namespace
}  // namespace rovsmc
