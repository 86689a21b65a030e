// Links the installed library and runs one second of the paper's ANTSMC loop.
#include <cstdio>
#include <rovsmc/closed_loop.hpp>
#include <rovsmc/scenario.hpp>
#include <rovsmc/simulation.hpp>

int main() {
  const rovsmc::Scenario scenario =
      rovsmc::default_scenario_with({"simulation.duration=1", "simulation.settling_time=0.5"});
  const rovsmc::ClosedLoop loop(scenario.loop_for(*scenario.find("antsmc")));
  const rovsmc::SimulationResult result =
      rovsmc::simulate(loop, scenario.initial, scenario.simulation);
  std::printf("ok=%d x=%.6f\n", result.ok ? 1 : 0, result.final_state.eta()[0]);
  return result.ok ? 0 : 1;
}
