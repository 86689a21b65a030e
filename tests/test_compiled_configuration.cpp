// The right-hand side's bodies compiled for a loop's configuration (compiled_configuration.hpp,
// src/simulation_loop.hpp) against the general body that reads every switch at run time: the
// configuration a loop computes, the body a run reports it took, and that both bodies give the
// same bits over a run (final state and every metric, which sum every step's outputs).
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "layouts.hpp"
#include "rovsmc/closed_loop.hpp"
#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/metrics.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/simulation.hpp"
#include "same_bits.hpp"

namespace rovsmc {
namespace {

ClosedLoopParameters with_controller(const ControllerParameters& controller) {
  ClosedLoopParameters p;
  p.controller = controller;
  return p;
}

// A layout of `count` thrusters (4 to 12) with B of rank 4: the four-thruster example, the first
// `count` of the BlueROV2 Heavy's eight (four vectored horizontal ones first), or the Heavy's
// eight with more vertical ones added.
ThrusterParameters layout_of(int count) {
  if (count == 4) return test::four_thruster_example();
  ThrusterParameters p = test::bluerov2_heavy();
  if (count <= 8) {
    p.layout.resize(static_cast<std::size_t>(count));
    return p;
  }
  for (int i = 8; i < count; ++i) {
    ThrusterSpec t = p.layout[4];
    t.name = "extra_" + std::to_string(i);
    t.position = Vec3(0.05 * i - 0.5, 0.1, 0.0);
    p.layout.push_back(t);
  }
  return p;
}

// A noisy, biased 500-Hz sensor (ten plant steps per sample, one step late).
SensorParameters noisy_sensor() {
  SensorParameters s;
  s.noise_std = Vec4::Constant(0.002);
  s.bias = make_vec4(0.001, 0.0, -0.001, 0.0);
  s.rate_hz = 500.0;
  s.latency = 0.0002;
  return s;
}

struct Case {
  std::string name;
  ClosedLoopParameters parameters;
};

// Configurations that have a compiled body: every law form, both allocations, the sensor, the
// boundary layer and fixed gains as values, every thruster count from 4 to 12, sampled.
std::vector<Case> compiled_cases() {
  std::vector<Case> cases;
  for (const auto& [name, controller] :
       {std::pair{"antsmc", antsmc_preset()}, std::pair{"ntsmc", ntsmc_preset()},
        std::pair{"smc", smc_preset()}}) {
    cases.push_back({name, with_controller(controller)});
    ClosedLoopParameters p = with_controller(controller);
    p.thrusters.allocation.method = AllocationMethod::wls;
    cases.push_back({std::string(name) + " wls", p});
    p = with_controller(controller);
    p.sensor = noisy_sensor();
    cases.push_back({std::string(name) + " sensor", p});
    p.thrusters.allocation.method = AllocationMethod::wls;
    cases.push_back({std::string(name) + " sensor wls", p});
    p = with_controller(controller);
    p.thrusters = test::bluerov2_heavy();
    cases.push_back({std::string(name) + " heavy", p});
  }
  ClosedLoopParameters p = with_controller(antsmc_preset());
  p.controller.law.boundary_layer = make_vec4(0.02, 0.0, 0.05, 0.01);
  cases.push_back({"antsmc boundary layer", p});
  p = with_controller(ntsmc_preset());
  p.controller.law.boundary_layer.setConstant(0.02);
  cases.push_back({"ntsmc boundary layer 0.02 (a paper run)", p});
  p = with_controller(antsmc_preset());
  p.controller.law.gain = GainLaw::fixed(Vec4::Constant(3.0));
  cases.push_back({"antsmc with a fixed K", p});
  p = with_controller(ntsmc_preset());
  p.controller.observer.gamma2 =
      GainLaw::adapted(Vec4::Constant(9.0), Vec4::Constant(0.05), Vec4::Zero());
  cases.push_back({"ntsmc with an adaptive gamma2", p});
  for (int count = 4; count <= kMaxThrusters; ++count) {
    p = with_controller(antsmc_preset());
    p.thrusters = layout_of(count);
    cases.push_back({"antsmc on " + std::to_string(count) + " thrusters", p});
    p.thrusters.allocation.method = AllocationMethod::wls;
    cases.push_back({"antsmc wls on " + std::to_string(count) + " thrusters", p});
  }
  p = with_controller(antsmc_preset());
  p.sampling.rate_hz = 100.0;
  cases.push_back({"antsmc sampled at 100 Hz", p});
  p.thrusters = layout_of(6);
  p.sensor = noisy_sensor();
  cases.push_back({"antsmc sampled on 6 thrusters with a sensor", p});
  return cases;
}

TEST(CompiledConfiguration, ALoopDescribesItsSwitches) {
  ClosedLoopParameters p = with_controller(ntsmc_preset());
  EXPECT_EQ(
      ClosedLoop(p).configuration(),
      (Configuration{true, false, LawForm::ntsmc, AllocationMethod::pseudoinverse, 5, false}));
  p.thrusters = layout_of(7);
  p.thrusters.allocation.method = AllocationMethod::wls;
  p.sensor = noisy_sensor();
  EXPECT_EQ(ClosedLoop(p).configuration(),
            (Configuration{true, false, LawForm::ntsmc, AllocationMethod::wls, 8, true}));
  p.sampling.rate_hz = 100.0;
  EXPECT_EQ(ClosedLoop(p).configuration(),
            (Configuration{true, true, LawForm::ntsmc, AllocationMethod::wls, 8, true}));
  EXPECT_EQ(ClosedLoop(with_controller(smc_preset())).configuration().form, LawForm::smc);
  EXPECT_EQ(ClosedLoop(with_controller(antsmc_preset())).configuration().form, LawForm::antsmc);
  for (int count = 1; count <= kMaxThrusters; ++count) {
    const int bucket = thruster_bucket(count);
    EXPECT_GE(bucket, count);
    EXPECT_TRUE(std::find(std::begin(kThrusterBuckets), std::end(kThrusterBuckets), bucket) !=
                std::end(kThrusterBuckets));
  }
}

// The configurations without a compiled body: a law of other exponents and open loop.
TEST(CompiledConfiguration, OtherExponentsAndOpenLoopTakeTheGeneralBody) {
  SimulationSettings settings;
  settings.duration = 0.1;
  ClosedLoopParameters exponents = with_controller(antsmc_preset());
  exponents.controller.law.phi[0] = 0.5;
  ClosedLoopParameters open_loop = with_controller(antsmc_preset());
  open_loop.controller.open_loop.enabled = true;
  for (const auto& [name, p] :
       {std::pair{"another exponent", exponents}, std::pair{"open loop", open_loop}}) {
    const ClosedLoop loop(p);
    EXPECT_FALSE(loop.configuration().compiled) << name;
    const SimulationResult r = simulate(loop, {}, settings);
    EXPECT_FALSE(r.body.compiled) << name;
    EXPECT_EQ(r.body, loop.configuration()) << name;
  }
}

// The body as text, for the messages: "ntsmc wls, bucket 8, sensor" or "general ...".
std::string text(const Configuration& c) {
  return std::string(c.compiled ? "" : "general body: ") + (c.sampled ? "sampled " : "") +
         name(c.form) + " " + name(c.allocation) + ", bucket " + std::to_string(c.thruster_bucket) +
         (c.sensor ? ", sensor" : ", ideal sensor");
}

void expect_same_run(const SimulationResult& a, const SimulationResult& b,
                     const std::string& name) {
  ASSERT_EQ(a.ok, b.ok) << name;
  EXPECT_EQ(a.final_time, b.final_time) << name;
  EXPECT_TRUE(test::same(a.final_state.x, b.final_state.x)) << name;
  for (const MetricInfo& metric : metric_list()) {
    EXPECT_TRUE(test::same(metric.values(a.metrics), metric.values(b.metrics)))
        << name << ": " << metric.name;
  }
}

// Every configuration of the table runs in the body compiled for it (the body the run reports
// is the loop's configuration, compiled: it fails if simulate() takes the general body) and
// gives the general body's bits over 0.4 s (2000 RK4 steps: the observer's transient, the
// thrusters saturated, the adaptive gains moving). The paper's 50-s runs are the golden files'.
TEST(CompiledConfiguration, EveryConfigurationTakesItsCompiledBodyWithTheGeneralBodysBits) {
  SimulationSettings settings;
  settings.duration = 0.4;
  settings.settling_time = 0.2;
  settings.allocation_metrics = true;
  for (const Case& c : compiled_cases()) {
    const ClosedLoop loop(c.parameters);
    ASSERT_TRUE(loop.configuration().compiled) << c.name;
    const SimulationResult compiled = simulate(loop, {}, settings);
    const SimulationResult general = detail::simulate_run_time_body(loop, {}, settings);
    EXPECT_TRUE(compiled.body.compiled) << c.name << ": " << text(compiled.body);
    EXPECT_EQ(compiled.body, loop.configuration())
        << c.name << ": " << text(compiled.body) << " for " << text(loop.configuration());
    EXPECT_FALSE(general.body.compiled) << c.name;
    expect_same_run(compiled, general, c.name);
  }
}

// A fault stops both bodies at the same step with the same state (a divergence limit the
// transient crosses).
TEST(CompiledConfiguration, AFaultStopsBothBodiesAlike) {
  SimulationSettings settings;
  settings.duration = 1.0;
  settings.divergence_limit = 0.25;
  const ClosedLoop loop(with_controller(antsmc_preset()));
  const SimulationResult compiled = simulate(loop, {}, settings);
  const SimulationResult general = detail::simulate_run_time_body(loop, {}, settings);
  ASSERT_FALSE(compiled.ok);
  EXPECT_TRUE(compiled.body.compiled);
  EXPECT_EQ(compiled.fault.time, general.fault.time);
  EXPECT_EQ(compiled.fault.state_index, general.fault.state_index);
  expect_same_run(compiled, general, "fault");
}

}  // namespace
}  // namespace rovsmc
