#include "rovsmc/kernel_from_scenario.hpp"

#include <string>
#include <vector>

namespace rovsmc {

SampledControllerParameters kernel_from_scenario(const Scenario& scenario,
                                                 std::string_view controller) {
  const NamedController* c = scenario.find(controller);
  const std::string name(controller);
  if (c == nullptr) {
    std::vector<std::string> known;
    for (const NamedController& k : scenario.controllers) known.push_back(k.name);
    throw ScenarioError("controller '" + name + "': no such controller in the scenario" +
                        did_you_mean(name, known));
  }
  if (!c->parameters.paper_composition()) {
    throw ScenarioError("controllers." + name + ": " + kernel_composition_refusal(c->parameters));
  }
  if (!c->sampling.sampled()) {
    throw ScenarioError("controllers." + name +
                        ": a continuous controller (no rate_hz), but the kernel runs once per "
                        "control period; give it a rate, e.g. --set controllers." +
                        name + ".rate_hz=100 (docs/kernel.md)");
  }
  return sampled_controller_parameters(scenario.loop_for(*c), scenario.simulation.step);
}

}  // namespace rovsmc
