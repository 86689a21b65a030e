// The right-hand side's bodies compiled for the paper's presets on five and on eight thrusters
// (compiled_configuration.hpp, src/simulation_loop.hpp)
// against the general body that reads every switch at run time: which loops take them, and that
// both give the same bits over a run (final state and every metric, which sum every step's
// outputs).
#include <gtest/gtest.h>

#include <string>
#include <tuple>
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

using PaperAntsmc = Known<LawForm::antsmc, 5, true, true>;
using PaperNtsmc = Known<LawForm::ntsmc, 5, false, false>;
using PaperSmc = Known<LawForm::smc, 5, false, false>;

ClosedLoopParameters with_controller(const ControllerParameters& controller) {
  ClosedLoopParameters p;
  p.controller = controller;
  return p;
}

TEST(CompiledConfiguration, ThePaperPresetsSatisfyTheirOwnAndNoOther) {
  const ClosedLoop antsmc(with_controller(antsmc_preset()));
  const ClosedLoop ntsmc(with_controller(ntsmc_preset()));
  const ClosedLoop smc(with_controller(smc_preset()));
  EXPECT_TRUE(antsmc.satisfies<PaperAntsmc>());
  EXPECT_FALSE(antsmc.satisfies<PaperNtsmc>());
  EXPECT_FALSE(antsmc.satisfies<PaperSmc>());
  EXPECT_TRUE(ntsmc.satisfies<PaperNtsmc>());
  EXPECT_FALSE(ntsmc.satisfies<PaperAntsmc>());
  EXPECT_FALSE(ntsmc.satisfies<PaperSmc>());
  EXPECT_TRUE(smc.satisfies<PaperSmc>());
  EXPECT_FALSE(smc.satisfies<PaperNtsmc>());
  EXPECT_TRUE(smc.satisfies<RunTime>());
}

// Every switch a Known configuration compiles away, changed one at a time on ANTSMC: the loop
// then no longer satisfies it (simulate() takes the general body, or with eight thrusters the
// Heavy's).
TEST(CompiledConfiguration, EachSwitchItCompilesAwayIsChecked) {
  std::vector<std::pair<std::string, ClosedLoopParameters>> cases;
  const ClosedLoopParameters paper = with_controller(antsmc_preset());
  ClosedLoopParameters p = paper;
  p.controller.law.boundary_layer[2] = 0.01;
  cases.emplace_back("boundary layer", p);
  p = paper;
  p.controller.open_loop.enabled = true;
  cases.emplace_back("open loop", p);
  p = paper;
  p.thrusters.allocation.method = AllocationMethod::wls;
  cases.emplace_back("wls allocation", p);
  p = paper;
  p.thrusters = test::bluerov2_heavy();
  cases.emplace_back("eight thrusters", p);
  p = paper;
  p.controller.law.gain = GainLaw::fixed(Vec4::Constant(3.0));
  cases.emplace_back("fixed K", p);
  p = paper;
  p.controller.observer.gamma2 = GainLaw::fixed(Vec4::Constant(9.0));
  cases.emplace_back("fixed gamma2", p);
  p = paper;
  p.controller.law.phi[0] = 0.5;
  cases.emplace_back("another exponent", p);
  for (const auto& [name, parameters] : cases) {
    EXPECT_FALSE(ClosedLoop(parameters).satisfies<PaperAntsmc>()) << name;
  }
}

void expect_same_run(const SimulationResult& a, const SimulationResult& b, const char* name) {
  ASSERT_EQ(a.ok, b.ok) << name;
  EXPECT_TRUE(test::same(a.final_state.x, b.final_state.x)) << name;
  for (const MetricInfo& metric : metric_list()) {
    EXPECT_TRUE(test::same(metric.values(a.metrics), metric.values(b.metrics)))
        << name << ": " << metric.name;
  }
}

using HeavyAntsmc = Known<LawForm::antsmc, 8, true, true>;
using HeavyNtsmc = Known<LawForm::ntsmc, 8, false, false>;
using HeavySmc = Known<LawForm::smc, 8, false, false>;

TEST(CompiledConfiguration, TheHeavysPresetsSatisfyTheirEightThrusterBodies) {
  for (const auto& [controller, antsmc, ntsmc, smc] :
       {std::tuple{antsmc_preset(), true, false, false},
        std::tuple{ntsmc_preset(), false, true, false},
        std::tuple{smc_preset(), false, false, true}}) {
    ClosedLoopParameters p = with_controller(controller);
    p.thrusters = test::bluerov2_heavy();
    const ClosedLoop loop(p);
    EXPECT_EQ(loop.satisfies<HeavyAntsmc>(), antsmc);
    EXPECT_EQ(loop.satisfies<HeavyNtsmc>(), ntsmc);
    EXPECT_EQ(loop.satisfies<HeavySmc>(), smc);
    EXPECT_FALSE(loop.satisfies<PaperAntsmc>());
  }
}

// The compiled bodies and the general one over 1 s (5000 RK4 steps, the observer's transient and
// the adaptive gains moving): the same bits, on the paper's five thrusters and the Heavy's
// eight. The paper's 50-s runs are the golden files'.
TEST(CompiledConfiguration, CompiledBodiesGiveTheGeneralBodysBits) {
  SimulationSettings settings;
  settings.duration = 1.0;
  settings.settling_time = 0.5;
  for (const bool heavy : {false, true}) {
    for (const auto& [name, controller] :
         {std::pair{"antsmc", antsmc_preset()}, std::pair{"ntsmc", ntsmc_preset()},
          std::pair{"smc", smc_preset()}}) {
      ClosedLoopParameters p = with_controller(controller);
      if (heavy) p.thrusters = test::bluerov2_heavy();
      const ClosedLoop loop(p);
      const std::string label = std::string(name) + (heavy ? " on eight thrusters" : "");
      expect_same_run(simulate(loop, {}, settings),
                      detail::simulate_run_time_body(loop, {}, settings), label.c_str());
    }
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
  EXPECT_EQ(compiled.fault.time, general.fault.time);
  EXPECT_EQ(compiled.fault.state_index, general.fault.state_index);
  expect_same_run(compiled, general, "fault");
}

}  // namespace
}  // namespace rovsmc
