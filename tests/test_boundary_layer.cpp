// What the boundary layer (eq. 65) does to ANTSMC's control effort, on full 50-s runs of the
// built-in paper scenario. The paper's claims (a)-(g) themselves are judged in one place,
// python/rovsmc_report.py, and asserted by tests/paper/test_claims.py; this is the fact behind
// the reading of claim (g2) there, which needs a run `rovsmc paper` does not make.
//
// "Reduces chattering" is measured on the total variation of tau, which also contains the
// smooth variation of a tau that follows a sinusoidal reference (about 4 A f per second for a
// sine of amplitude A). For NTSMC and SMC, whose switching dominates, the boundary layer cuts it
// at least tenfold (claim g2). ANTSMC's adaptive K_hat is already small (about 0.02), so its
// switching is a fraction of its total variation; for it, (g2) asks only for a reduction, and
// this test states why that is all there is to reduce: with the boundary layer its total
// variation comes within 20 % of the floor measured with the switching term made linear
// everywhere (Delta = 1000), and that floor is below the sgn run's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {
namespace {

Metrics antsmc_with(const std::vector<std::string>& overrides) {
  const Scenario scenario = default_scenario_with(overrides);
  ClosedLoopParameters p = scenario.loop;
  p.controller = scenario.find("antsmc")->parameters;
  const SimulationResult result = simulate(ClosedLoop(p), scenario.initial, scenario.simulation);
  EXPECT_TRUE(result.ok);
  return result.metrics;
}

TEST(BoundaryLayer, BringsAntsmcsEffortToItsLinearSwitchingFloor) {
  const Metrics sgn = antsmc_with({});
  const Metrics bl = antsmc_with({"controllers.antsmc.law.boundary_layer=0.02"});
  const Metrics floor = antsmc_with({"controllers.antsmc.law.boundary_layer=1000"});
  for (int i = 0; i < kDof; ++i) {
    EXPECT_LT(bl.tau_total_variation[i], 1.2 * floor.tau_total_variation[i]) << "DOF " << i;
    EXPECT_LT(floor.tau_total_variation[i], sgn.tau_total_variation[i]) << "DOF " << i;
  }
}

}  // namespace
}  // namespace rovsmc
