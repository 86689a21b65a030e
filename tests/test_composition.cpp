// Controllers as compositions (composition.hpp, composition_controller.hpp, docs/baselines.md):
// the update clock, the scenario keys of each estimator and law, the refusals, the runs of the
// baselines on the shipped vehicles and the fail-safe of the discrete controller.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "rovsmc/composition_controller.hpp"
#include "rovsmc/kernel_from_scenario.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError thrown";
  return "";
}

Scenario scenario(const std::string& text) {
  return parse_scenario(text, "composition.yaml");
}

SimulationResult run(const Scenario& s, const std::string& controller) {
  const NamedController* c = s.find(controller);
  EXPECT_NE(c, nullptr) << controller;
  const ClosedLoop loop(s.loop_for(*c));
  return simulate(loop, s.initial, s.simulation);
}

// --- the update clock ----------------------------------------------------------------------

// ArduSub's 400 Hz on the paper's 0.2-ms grid is 12.5 steps: updates at the first step at or
// after each 2.5 ms, 12 and 13 steps apart, exactly 400 in a second.
TEST(UpdateClock, AFractionalPeriodAlternatesItsTwoIntervalsAndKeepsItsRate) {
  const UpdateClock clock(0.0025, 0.0002);
  EXPECT_EQ(clock.steps_lo(), 12);
  EXPECT_EQ(clock.steps_hi(), 13);
  const std::int64_t expected[] = {0, 13, 25, 38, 50, 63, 75};
  for (int j = 0; j < 7; ++j) EXPECT_EQ(clock.first_step(j), expected[j]) << j;
  EXPECT_EQ(clock.first_step(400), 5000);
  UpdateClock running(0.0025, 0.0002);
  int updates = 0;
  for (std::int64_t k = 0; k < 5000; ++k) updates += running.due(k) ? 1 : 0;
  EXPECT_EQ(updates, 400);
}

TEST(UpdateClock, AWholePeriodIsCountedInIntegers) {
  const UpdateClock clock(0.01, 0.0002);
  EXPECT_EQ(clock.steps_lo(), 50);
  EXPECT_EQ(clock.steps_hi(), 50);
  EXPECT_EQ(clock.first_step(3), 150);
  EXPECT_EQ(clock.first_step(1000000), 50000000);
  const UpdateClock every_step(0.0002, 0.0002);
  EXPECT_EQ(every_step.first_step(7), 7);
}

// --- scenario keys ---------------------------------------------------------------------------

TEST(CompositionKeys, PresetPidIsArduSubsCascadeOnAKalmanFilter) {
  const Scenario s = scenario("controllers: {pid: {}}\n");
  const ControllerParameters& c = s.controllers.at(0).parameters;
  EXPECT_EQ(c.estimator, EstimatorType::kalman);
  EXPECT_EQ(c.law_type, LawType::pid);
  EXPECT_FALSE(c.paper_composition());
  EXPECT_EQ(c.pid.period, 0.0025);
  EXPECT_EQ(c.pid.velocity_z_p, 8.0);
  // The paper's presets are the paper's composition.
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    EXPECT_TRUE(preset(name)->paper_composition()) << name;
  }
}

TEST(CompositionKeys, EachPartReadsItsOwnKeysAndTheWriterWritesTheChosenOnes) {
  const Scenario s = scenario(
      "controllers:\n"
      "  lev: {preset: antsmc, observer: {type: levant, lipschitz: [2, 2, 3, 20], lambda0: 1.2}}\n"
      "  kal: {preset: smc, observer: {type: kalman, measurement_std: 0.002}}\n"
      "  pid: {observer: {type: ideal}, law: {velocity_xy_p: 2.5, period: 0.002}}\n");
  const ControllerParameters& lev = s.controllers[0].parameters;
  EXPECT_EQ(lev.estimator, EstimatorType::levant);
  EXPECT_EQ(lev.levant.lipschitz, (Vec4{2, 2, 3, 20}));
  EXPECT_EQ(lev.levant.lambda0, 1.2);
  EXPECT_EQ(lev.law_type, LawType::tsm);
  EXPECT_EQ(s.controllers[1].parameters.kalman.measurement_std, Vec4::Constant(0.002));
  const ControllerParameters& pid = s.controllers[2].parameters;
  EXPECT_EQ(pid.estimator, EstimatorType::ideal);
  EXPECT_EQ(pid.pid.velocity_xy_p, 2.5);
  EXPECT_EQ(pid.pid.period, 0.002);

  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("type: levant"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("velocity_xy_p: 2.5"), std::string::npos) << yaml;
  // pid's law has no tsm keys, and an ideal estimator none at all.
  const std::size_t pid_at = yaml.find("  pid:");
  ASSERT_NE(pid_at, std::string::npos);
  EXPECT_EQ(yaml.find("alpha", pid_at), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("gamma1", pid_at), std::string::npos) << yaml;
  const Scenario back = scenario(yaml);
  ASSERT_EQ(back.controllers.size(), 3u);
  EXPECT_EQ(back.controllers[0].parameters.levant.lipschitz, lev.levant.lipschitz);
  EXPECT_EQ(back.controllers[2].parameters.pid.velocity_xy_p, 2.5);
  EXPECT_EQ(back.controllers[2].parameters.estimator, EstimatorType::ideal);
  EXPECT_EQ(to_yaml(back), yaml);
}

TEST(CompositionKeys, KeysOfAPartNotChosenAndBadTypesAreRefusedWithTheirPlace) {
  const std::string other = error_of([] {
    scenario("controllers:\n  a: {preset: antsmc, observer: {type: levant, gamma1: 8}}\n");
  });
  EXPECT_NE(other.find("composition.yaml:2:"), std::string::npos) << other;
  EXPECT_NE(other.find("controllers.a.observer.gamma1"), std::string::npos) << other;
  EXPECT_NE(other.find("a key of type sliding_mode"), std::string::npos) << other;
  EXPECT_NE(other.find("type is levant"), std::string::npos) << other;

  const std::string law =
      error_of([] { scenario("controllers:\n  a: {preset: pid, law: {k1: 2}}\n"); });
  EXPECT_NE(law.find("controllers.a.law.k1"), std::string::npos) << law;
  EXPECT_NE(law.find("a key of type tsm"), std::string::npos) << law;

  const std::string type =
      error_of([] { scenario("controllers:\n  a: {preset: antsmc, observer: {type: ekf}}\n"); });
  EXPECT_NE(type.find("controllers.a.observer.type"), std::string::npos) << type;
  EXPECT_NE(type.find("allowed: sliding_mode, levant, kalman, ideal"), std::string::npos) << type;

  const std::string range =
      error_of([] { scenario("controllers:\n  a: {preset: pid, law: {rate_yaw_p: -1}}\n"); });
  EXPECT_NE(range.find("controllers.a.law.rate_yaw_p"), std::string::npos) << range;
  EXPECT_NE(range.find("rate_yaw_p > 0"), std::string::npos) << range;
}

TEST(CompositionKeys, RelationsOfTheDiscreteControllersAreChecked) {
  const std::string rate = error_of([] { scenario("controllers: {pid: {rate_hz: 100}}\n"); });
  EXPECT_NE(rate.find("controllers.pid.rate_hz"), std::string::npos) << rate;
  EXPECT_NE(rate.find("law.period"), std::string::npos) << rate;

  const std::string fast =
      error_of([] { scenario("controllers: {pid: {law: {period: 0.0001}}}\n"); });
  EXPECT_NE(fast.find("controllers.pid.law.period"), std::string::npos) << fast;
  EXPECT_NE(fast.find("simulation.step"), std::string::npos) << fast;

  const std::string nyquist = error_of(
      [] { scenario("controllers: {pid: {law: {period: 0.02, throttle_filter_hz: 30}}}\n"); });
  EXPECT_NE(nyquist.find("controllers.pid.law.throttle_filter_hz"), std::string::npos) << nyquist;
  EXPECT_NE(nyquist.find("1 / (2 period) = 25"), std::string::npos) << nyquist;

  const std::string open = error_of([] {
    scenario("controllers: {o: {preset: open_loop, tau: [1, 0, 0, 0], law: {type: pid}}}\n");
  });
  EXPECT_NE(open.find("open_loop"), std::string::npos) << open;

  const std::string substeps = error_of([] {
    scenario(
        "controllers: {a: {preset: smc, observer: {type: ideal}, rate_hz: 100, substeps: 4}}\n");
  });
  EXPECT_NE(substeps.find("controllers.a.substeps"), std::string::npos) << substeps;

  const std::string saturate =
      error_of([] { scenario("thrusters: {saturate: false}\ncontrollers: {pid: {}}\n"); });
  EXPECT_NE(saturate.find("thrusters.saturate"), std::string::npos) << saturate;
}

TEST(CompositionKeys, TheKernelRefusesTheOtherCompositionsNamingThem) {
  const Scenario s = scenario(
      "controllers: {lev: {preset: smc, observer: {type: levant}, "
      "rate_hz: 100}}\n");
  const std::string why = error_of([&] { kernel_from_scenario(s, "lev"); });
  EXPECT_NE(why.find("controllers.lev"), std::string::npos) << why;
  EXPECT_NE(why.find("observer.type levant with law.type tsm"), std::string::npos) << why;
}

// --- runs --------------------------------------------------------------------------------------

// The RMS tracking error of each DOF after `settle` seconds, from the run's metrics.
Vec4 tracking(const SimulationResult& r) {
  return r.metrics.tracking_rms;
}

// ArduSub's PID holds the BlueROV2 Heavy on the paper's reference with every estimator (the
// RMS of each DOF below a fifth of the 0.1 amplitude; docs/baselines.md has the numbers).
TEST(CompositionRuns, PidHoldsTheHeavyWithEveryEstimator) {
  const Scenario s = parse_scenario(
      "vehicle: bluerov2_heavy\nsimulation: {duration: 30}\ncontrollers:\n"
      "  kalman: {preset: pid}\n"
      "  ideal: {preset: pid, observer: {type: ideal}}\n"
      "  asmo: {preset: antsmc, law: {type: pid}}\n"
      "  levant: {preset: pid, observer: {type: levant, lipschitz: [2, 2, 2, 20]}}\n",
      "heavy_pid.yaml");
  for (const NamedController& c : s.controllers) {
    const SimulationResult r = run(s, c.name);
    ASSERT_TRUE(r.ok) << c.name;
    EXPECT_FALSE(r.body.compiled) << c.name;
    for (int i = 0; i < kDof; ++i) EXPECT_LT(tracking(r)[i], 0.02) << c.name << " DOF " << i;
  }
}

// Each estimator converges on the paper's run (ANTSMC's law on POLARIS): its position error
// enters the observer band of the metrics, and its velocity error is small after settling.
TEST(CompositionRuns, EachEstimatorConvergesOnThePapersRun) {
  const Scenario s = scenario(
      "simulation: {duration: 20}\ncontrollers:\n"
      "  asmo: {preset: antsmc}\n"
      "  levant: {preset: antsmc, observer: {type: levant, lipschitz: [2, 2, 2, 2]}}\n"
      "  kalman: {preset: antsmc, observer: {type: kalman}}\n"
      "  ideal: {preset: antsmc, observer: {type: ideal}}\n");
  for (const NamedController& c : s.controllers) {
    const SimulationResult r = run(s, c.name);
    ASSERT_TRUE(r.ok) << c.name;
    for (int i = 0; i < kDof; ++i) {
      EXPECT_TRUE(std::isfinite(r.metrics.observer_convergence_time[i])) << c.name << " " << i;
      EXPECT_LT(r.metrics.velocity_estimate_rms[i], 0.05) << c.name << " " << i;
      EXPECT_LT(tracking(r)[i], 0.05) << c.name << " " << i;
    }
  }
}

// --- the discrete controller's fail-safe -------------------------------------------------------

// A non-finite measurement drives the Kalman filter's estimate non-finite: the law's tau is
// replaced by zero, so the command reaching the thrusters is finite and within the limits, and
// the estimate keeps the NaN for the caller's fault check.
TEST(CompositionController, ANonFiniteEstimateGivesAFiniteBoundedCommand) {
  const Scenario s = scenario("controllers: {k: {preset: antsmc, observer: {type: kalman}}}\n");
  const ClosedLoop loop(s.loop_for(s.controllers.at(0)));
  CompositionController c(loop.controller(), loop.nominal_model(), 0.01, 0.01);
  c.reset(Vec4::Zero(), Vec4::Zero());
  CompositionInputs in;
  in.dt = 0.01;
  in.measured = PositionMeasurement::of(Vec4::Constant(0.05));
  EXPECT_FALSE(c.update(in).tau_replaced);
  in.measured.eta[1] = std::numeric_limits<double>::quiet_NaN();
  const CompositionOutput& out = c.update(in);
  EXPECT_TRUE(out.tau_replaced);
  EXPECT_FALSE(out.eta_hat.allFinite());
  EXPECT_TRUE(out.command.allFinite());
  EXPECT_EQ(out.tau, Vec4::Zero());
  const ThrusterParameters& t = s.loop.thrusters;
  for (int i = 0; i < loop.thrusters().count(); ++i) {
    EXPECT_LE(out.command[i], t.max_forward) << i;
    EXPECT_GE(out.command[i], t.max_backward) << i;
  }
}

}  // namespace
}  // namespace rovsmc
