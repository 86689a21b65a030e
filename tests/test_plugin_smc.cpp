// A plugin that reimplements the paper's SMC law (examples/plugin/smc_plugin.c) on the paper's
// sliding-mode observer, evaluated in every RK4 stage (law.update continuous), reproduces the
// paper's `smc` run (issue 25): the paper scenario's full 50-s run of both, every logged sample
// of eta, nu, eta_hat, nu_hat, tau, the thrust f and the command f_cmd within 1e-9 (absolute;
// the largest magnitudes in the run are 0.22 (eta, nu and their estimates), 3.2 N (thrust) and
// 28.4 N (tau), so this is also at most 1e-9 relative to each quantity's scale). The plugin writes
// the law's arithmetic in the library's order, and the measured run is bit for bit the same
// (docs/plugins.md, "Reproducing smc"). Also: the ABI-2 inputs as the plugin sees them, and a fault
// in a stage as the run's numerical fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rovsmc;

const fs::path kSmc = ROVSMC_SMC_PLUGIN;
const fs::path kFaulty = ROVSMC_FAULTY_PLUGIN;

// The compared quantities of one logged row: eta, nu, eta_hat, nu_hat, tau (4 each), then the
// thrust f and the command f_cmd (kMaxThrusters each).
constexpr int kQuantities = 5 * kDof + 2 * kMaxThrusters;
constexpr std::array<const char*, 7> kGroups = {"eta", "nu",     "eta_hat", "nu_hat",
                                                "tau", "thrust", "command"};
int group_of(int i) {
  return i < 5 * kDof ? i / kDof : 5 + (i - 5 * kDof) / kMaxThrusters;
}

struct Rows final : LogSink {
  std::vector<double> t;
  std::vector<std::array<double, kQuantities>> values;
  void write(const LogRow& row) override {
    std::array<double, kQuantities> v{};
    const ClosedLoopState& x = *row.state;
    for (int i = 0; i < kDof; ++i) {
      v[i] = x.eta()[i];
      v[kDof + i] = x.nu()[i];
      v[2 * kDof + i] = x.eta_hat()[i];
      v[3 * kDof + i] = x.nu_hat()[i];
      v[4 * kDof + i] = row.outputs->tau[i];
    }
    for (int i = 0; i < kMaxThrusters; ++i) {
      v[5 * kDof + i] = x.thrust()[i];
      v[5 * kDof + kMaxThrusters + i] = row.outputs->command[i];
    }
    t.push_back(row.t);
    values.push_back(v);
  }
};

// The largest |a - b| of each group over every row, and the rows equal in every quantity.
struct Comparison {
  std::array<double, kGroups.size()> worst{};
  std::size_t identical = 0;
  std::string text() const {
    std::string out;
    for (std::size_t g = 0; g < kGroups.size(); ++g) {
      char number[64];
      std::snprintf(number, sizeof number, " %s %.3g", kGroups[g], worst[g]);
      out += number;
    }
    return out + "; rows identical in every quantity: " + std::to_string(identical);
  }
  double max() const { return *std::max_element(worst.begin(), worst.end()); }
};
Comparison compare(const Rows& a, const Rows& b) {
  Comparison c;
  EXPECT_EQ(a.t.size(), b.t.size());
  for (std::size_t r = 0; r < std::min(a.t.size(), b.t.size()); ++r) {
    EXPECT_EQ(a.t[r], b.t[r]);
    bool same = true;
    for (int i = 0; i < kQuantities; ++i) {
      const double d = std::abs(a.values[r][i] - b.values[r][i]);
      c.worst[group_of(i)] = std::max(c.worst[group_of(i)], std::isnan(d) ? INFINITY : d);
      same = same && a.values[r][i] == b.values[r][i];
    }
    c.identical += same ? 1 : 0;
  }
  return c;
}

Scenario scenario(const std::string& controllers) {
  WorkLimits limits;
  limits.allowed_plugins = {kSmc.string(), kFaulty.string()};
  return parse_scenario("controllers:\n" + controllers, "plugin_smc.yaml", {}, limits);
}

SimulationResult run(const Scenario& s, const std::string& name, Rows* rows) {
  const NamedController* c = s.find(name);
  EXPECT_NE(c, nullptr) << name;
  const ClosedLoop loop(s.loop_for(*c));
  return simulate(loop, s.initial, s.simulation, rows);
}

TEST(PluginSmc, ContinuousPluginReproducesThePapersSmcRun) {
  const Scenario s =
      scenario("  smc: {}\n  smc_plugin: {preset: smc, plugin: '" + kSmc.string() +
               "', parameters: {beta: 1, k1: 0, gain: 3}, law: {update: continuous}}\n");
  ASSERT_EQ(s.find("smc_plugin")->parameters.law_type, LawType::plugin);
  ASSERT_EQ(s.find("smc_plugin")->parameters.plugin.update, PluginUpdate::continuous);
  Rows paper, plugin;
  const SimulationResult a = run(s, "smc", &paper);
  const SimulationResult b = run(s, "smc_plugin", &plugin);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok) << b.fault.time << " " << b.fault.state_index;
  ASSERT_EQ(paper.t.size(), plugin.t.size());
  ASSERT_EQ(paper.t.size(), 50001u);  // 50 s, a row every 1 ms, both ends

  const Comparison c = compare(paper, plugin);
  const std::string report =
      "max |smc - smc_plugin| over " + std::to_string(paper.t.size()) + " rows:" + c.text();
  for (std::size_t g = 0; g < kGroups.size(); ++g) EXPECT_LE(c.worst[g], 1e-9) << kGroups[g];
  std::printf("%s\n", report.c_str());
  RecordProperty("comparison", report);
  // The final state too (the metrics are computed from every step, not only the logged ones).
  EXPECT_LE((a.final_state.x - b.final_state.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((a.metrics.tracking_rms - b.metrics.tracking_rms).cwiseAbs().maxCoeff(), 1e-9);
}

// The smc run against the plugin with the switching gain K = `gain` instead of 3.
Comparison with_gain(const std::string& gain) {
  const Scenario s = scenario("  smc: {}\n  off: {preset: smc, plugin: '" + kSmc.string() +
                              "', parameters: {gain: " + gain + "}, law: {update: continuous}}\n");
  Rows paper, off;
  EXPECT_TRUE(run(s, "smc", &paper).ok);
  EXPECT_TRUE(run(s, "off", &off).ok);
  const Comparison c = compare(paper, off);
  std::printf("K = %s: max |smc - plugin|:%s\n", gain.c_str(), c.text().c_str());
  return c;
}

TEST(PluginSmc, TheComparisonSeesAGainOffByOneUlpAndByAMillionth) {
  // The controls of the test above. K one ulp above smc's 3 (3 (1 + 2^-52)): no row is the same
  // any more, so the bit-for-bit agreement above is the plugin's arithmetic, not a comparison
  // that cannot see a difference. Measured: 1.1e-14 at most (in tau), no sgn decision flipped.
  // K 1e-6 relative off: some sgn(s) flips at another stage, and a sample of tau differs by a
  // switching jump (measured 49.6 N; nu_hat 1.5e-3): agreement to 1e-9 needs the same signs.
  const Comparison ulp = with_gain("3.0000000000000004");
  EXPECT_EQ(ulp.identical, 0u);
  EXPECT_GT(ulp.max(), 0.0);
  EXPECT_GT(with_gain("3.000003").max(), 1e-9);
}

TEST(PluginSmc, SampledAtEveryStepIsNotTheContinuousLaw) {
  // The same plugin with law.update sampled (one update per plant step, the command held over
  // the step's stages) runs and tracks, but it is another loop than the paper's: the
  // comparison above needs the continuous mode.
  const Scenario s =
      scenario("  smc: {}\n  sampled: {preset: smc, plugin: '" + kSmc.string() + "'}\n");
  Rows paper, sampled;
  ASSERT_TRUE(run(s, "smc", &paper).ok);
  ASSERT_TRUE(run(s, "sampled", &sampled).ok);
  double worst = 0.0;
  for (std::size_t r = 0; r < paper.t.size(); ++r) {
    for (int i = 0; i < kDof; ++i) {
      worst = std::max(worst, std::abs(paper.values[r][i] - sampled.values[r][i]));
    }
  }
  EXPECT_GT(worst, 1e-9);  // not the same run
  EXPECT_LT(worst, 1e-2);  // but the same law: it tracks as smc does
}

TEST(PluginSmc, PluginSeesTheEstimatesAndTheMeasuredHeading) {
  rovsmc_plugin_vehicle vehicle{};
  vehicle.thruster_count = 5;
  PluginController echo = PluginController::load(kFaulty, {{"echo_estimates", {1.0}}}, vehicle,
                                                 0.01, PluginUpdate::continuous);
  ASSERT_TRUE(echo.continuous());
  ExternalLawInputs in;
  in.eta = Vec4(1, 2, 3, 0.5);
  in.cos_psi = 0.25;  // not cos 0.5: the host's values are passed, not recomputed
  in.sin_psi = 0.75;
  in.eta_hat = Vec4(-1.5, 0, 0, 0);
  in.nu_hat = Vec4(0, 0, 0, 0.125);
  for (const PluginResult& r : {echo.step(in), echo.evaluate(in)}) {
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.tau, Vec4(-1.5, 0.125, 0.25, 0.75));
  }
}

// A stage's fault (continuous: rovsmc_plugin_evaluate) stops the run as a numerical fault, at
// the first stage at or after the plugin's fault time, from the state of that step's start.
void expect_stage_fault(const std::string& parameter, PluginFault fault) {
  const Scenario s = scenario("  bad: {plugin: '" + kFaulty.string() + "', parameters: {" +
                              parameter + ": 0.5}, law: {update: continuous}}\n");
  const SimulationResult r = run(s, "bad", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.fault.state_index, kControllerOutputFault);
  EXPECT_EQ(r.fault.value, static_cast<double>(fault));
  EXPECT_GE(r.fault.time, 0.5);
  EXPECT_LT(r.fault.time, 0.5 + 1e-3);
  EXPECT_LT(r.final_time, r.fault.time);
  EXPECT_TRUE(r.final_state.x.allFinite());
}

TEST(PluginSmc, StageFaultIsTheRunsNumericalFault) {
  expect_stage_fault("nan_time", PluginFault::non_finite_tau);
  expect_stage_fault("fault_time", PluginFault::evaluate_failed);
}

TEST(PluginSmc, ContinuousIsRefusedWhereItCannotRun) {
  const auto error = [](const std::string& controllers) {
    try {
      (void)scenario(controllers);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string rate =
      error("  c: {plugin: '" + kSmc.string() + "', rate_hz: 100, law: {update: continuous}}\n");
  EXPECT_NE(rate.find("controllers.c.rate_hz: rate_hz is given with law.update continuous"),
            std::string::npos)
      << rate;
  const std::string kalman = error("  c: {plugin: '" + kSmc.string() +
                                   "', observer: {type: kalman}, law: {update: continuous}}\n");
  EXPECT_NE(kalman.find("controllers.c.law.update: law.update continuous runs on an estimator "
                        "integrated with the plant, and observer.type is kalman"),
            std::string::npos)
      << kalman;
  const std::string tsm = error("  c: {preset: smc, law: {update: continuous}}\n");
  EXPECT_NE(tsm.find("'update' is a key of type plugin"), std::string::npos) << tsm;
  const std::string bad = error("  c: {plugin: '" + kSmc.string() + "', law: {update: always}}\n");
  EXPECT_NE(bad.find("controllers.c.law.update"), std::string::npos) << bad;
  EXPECT_NE(bad.find("sampled, continuous"), std::string::npos) << bad;
}

}  // namespace
