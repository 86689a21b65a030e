// The Plant (plant.hpp) is simulate()'s plant: driven at the samples by the commands of the
// scenario's sampled kernel, it gives the trajectory of simulate() with that kernel bit for bit,
// on every vehicle; and the facts of the plant alone (thrust lag, limits, steps_in).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rovsmc/plant.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "same_bits.hpp"

namespace rovsmc {
namespace {

// The true state of every logged row.
class StateSink final : public LogSink {
 public:
  void write(const LogRow& row) override {
    times.push_back(row.t);
    states.push_back(*row.state);
  }
  std::vector<double> times;
  std::vector<ClosedLoopState> states;
};

// simulate() of `controller` sampled at `rate_hz`, logged every step, against a Plant driven
// by the same kernel from outside, as a hardware-in-the-loop script would.
void expect_plant_is_the_simulation(const Scenario& s, const std::string& name) {
  SCOPED_TRACE(name);
  const NamedController* controller = s.find(name);
  ASSERT_NE(controller, nullptr);
  ASSERT_TRUE(controller->sampling.sampled());
  const ClosedLoopParameters loop = s.loop_for(*controller);
  SimulationSettings settings = s.simulation;
  settings.log_interval = settings.step;
  StateSink sink;
  const SimulationResult result = simulate(ClosedLoop(loop), s.initial, settings, &sink);
  ASSERT_TRUE(result.ok);

  // The scenario's loop (the controller's parameters are not used); loop_for: with the run's
  // horizon, over which an ocean current's knots are drawn.
  Plant plant(loop, s.initial, s.simulation.step);
  SampledController kernel(sampled_controller_parameters(loop, s.simulation.step));
  kernel.reset(s.initial.eta_hat, s.initial.nu_hat);
  const std::int64_t every = controller->sampling.period_steps(s.simulation.step);
  const std::int64_t n = settings.steps();
  ASSERT_EQ(sink.states.size(), static_cast<std::size_t>(n + 1));
  const ClosedLoop signals(s.loop);
  ThrustVector command = ThrustVector::Zero();
  for (std::int64_t k = 0; k <= n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(plant.time(), sink.times[i]);
    const ClosedLoopState& x = sink.states[i];
    ASSERT_TRUE(test::same(plant.state().eta(), x.eta())) << "step " << k;
    ASSERT_TRUE(test::same(plant.state().nu(), x.nu())) << "step " << k;
    ASSERT_TRUE(test::same(plant.state().thrust(), x.thrust())) << "step " << k;
    if (k == n) break;
    if (k % every == 0) {
      TimeSignals at;
      signals.time_signals(plant.time(), at);
      command = kernel.update(plant.time(), plant.state().eta(), at.reference).command;
    }
    plant.step(command);
  }
}

TEST(Plant, DrivenByTheKernelIsTheSampledSimulationBitForBit) {
  const std::vector<std::string> sampled = {"simulation.settling_time=0", "simulation.duration=3",
                                            "controllers.antsmc.rate_hz=100",
                                            "controllers.smc.rate_hz=50"};
  const Scenario paper = default_scenario_with(sampled);
  expect_plant_is_the_simulation(paper, "antsmc");
  expect_plant_is_the_simulation(paper, "smc");
  const Scenario heavy = load_scenario(
      std::string(ROVSMC_SOURCE_DIR) + "/scenarios/bluerov2_heavy.yaml",
      {"simulation.settling_time=0", "simulation.duration=2", "controllers.antsmc.rate_hz=100"});
  expect_plant_is_the_simulation(heavy, "antsmc");
  const Scenario vectored = load_scenario(
      std::string(ROVSMC_SOURCE_DIR) + "/examples/vehicles/bluerov2_vectored6_scenario.yaml",
      {"simulation.settling_time=0", "simulation.duration=2", "controllers.antsmc.rate_hz=50"});
  expect_plant_is_the_simulation(vectored, "antsmc");
  // In an ocean current with a Gauss-Markov part (docs/model.md, section 11).
  const Scenario current = load_scenario(
      std::string(ROVSMC_SOURCE_DIR) + "/scenarios/bluerov2_heavy_current.yaml",
      {"simulation.settling_time=0", "simulation.duration=2", "controllers.antsmc.rate_hz=100"});
  expect_plant_is_the_simulation(current, "antsmc");
}

TEST(Plant, ThrustFollowsTheCommandWithTheFirstOrderLag) {
  ClosedLoopParameters p;  // the paper's: T_thr = 0.2 s, limits [-3.2, 1.6] N
  const double h = 2e-4;
  Plant plant(p, InitialConditions{}, h);
  ThrustVector command = ThrustVector::Zero();
  command[0] = 1.0;
  command[4] = -2.0;
  plant.steps(command, 1000);  // 0.2 s, one time constant
  const double t = plant.time();
  EXPECT_DOUBLE_EQ(t, 0.2);
  const double fraction = 1.0 - std::exp(-t / 0.2);
  EXPECT_NEAR(plant.state().thrust()[0], 1.0 * fraction, 1e-12);
  EXPECT_NEAR(plant.state().thrust()[4], -2.0 * fraction, 1e-12);
  EXPECT_EQ(plant.state().thrust()[1], 0.0);
  plant.reset();
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.step_count(), 0);
  EXPECT_TRUE(test::same(plant.state().eta(), InitialConditions{}.eta));
  EXPECT_EQ(plant.state().thrust().cwiseAbs().maxCoeff(), 0.0);
}

TEST(Plant, CommandsAreClampedToTheLimitsAndEntriesPastTheCountIgnored) {
  ClosedLoopParameters p;
  Plant plant(p, InitialConditions{}, 2e-4);
  ThrustVector command = ThrustVector::Constant(100.0);
  command[1] = -100.0;
  plant.step(command);
  EXPECT_EQ(plant.command()[0], p.thrusters.max_forward);
  EXPECT_EQ(plant.command()[1], p.thrusters.max_backward);
  EXPECT_EQ(plant.command()[5], 0.0);  // the paper has five thrusters
  EXPECT_EQ(plant.state().thrust()[5], 0.0);
}

TEST(Plant, StepsInIsAWholeNumberOfSteps) {
  const Plant plant(ClosedLoopParameters{}, InitialConditions{}, 2e-4);
  EXPECT_EQ(plant.steps_in(2e-4), 1);
  EXPECT_EQ(plant.steps_in(0.01), 50);
  EXPECT_EQ(plant.steps_in(0.02), 100);
  EXPECT_EQ(plant.steps_in(3e-4), std::nullopt);
  EXPECT_EQ(plant.steps_in(1e-4), std::nullopt);
  EXPECT_EQ(plant.steps_in(0.0), std::nullopt);
  EXPECT_EQ(plant.steps_in(-0.01), std::nullopt);
  EXPECT_EQ(plant.steps_in(std::nan("")), std::nullopt);
  EXPECT_EQ(plant.steps_in(INFINITY), std::nullopt);
}

}  // namespace
}  // namespace rovsmc
