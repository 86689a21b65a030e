// A plugin law in a scenario (docs/plugins.md, "In a scenario"), end to end through the CLI:
// refused unless --allow-plugin names it, run by `rovsmc run`, `rovsmc study` and `rovsmc tune`
// (its parameters drawn and tuned by name), a broken plugin a bad input naming it, and a
// non-finite output a numerical fault like any other.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_support.hpp"

namespace rovsmc {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::read;
using test::rovsmc;
using test::write_file;

const std::string kPd = ROVSMC_PD_PLUGIN;
const std::string kFaulty = ROVSMC_FAULTY_PLUGIN;
const std::string kMissingUpdate = ROVSMC_MISSING_UPDATE_PLUGIN;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The paper's run for 4 s with antsmc and a plugin controller `pd` (the example PD) at 100 Hz.
fs::path pd_scenario(const fs::path& dir, const std::string& library = kPd,
                     const std::string& parameters = "{kp: 20, kd: [10, 10, 10, 2]}") {
  return write_file(dir, "pd.yaml",
                    "simulation: {duration: 4, settling_time: 2}\n"
                    "controllers:\n"
                    "  antsmc: {}\n"
                    "  pd:\n"
                    "    plugin: '" +
                        library + "'\n    parameters: " + parameters + "\n    rate_hz: 100\n");
}

TEST(PluginCli, AScenarioNamingAPluginIsRefusedUnlessTheCommandLineAllowsIt) {
  const fs::path dir = fresh_dir("plugin_cli_", "refused");
  const fs::path scenario = pd_scenario(dir);
  const auto refused =
      rovsmc("run --scenario " + scenario.string() + " --out " + (dir / "out").string() + " -q");
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_TRUE(contains(refused.output,
                       "pd.yaml:5:13: controllers.pd.plugin: refusing to load "
                       "the plugin"))
      << refused.output;
  EXPECT_TRUE(contains(refused.output,
                       "allow it with --allow-plugin " + fs::weakly_canonical(kPd).string()))
      << refused.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "pd.csv"));
  // Another library allowed is not this one.
  const auto other = rovsmc("run --scenario " + scenario.string() + " --allow-plugin " + kFaulty +
                            " --out " + (dir / "out").string() + " -q");
  EXPECT_EQ(other.status, 2) << other.output;
  // `rovsmc check` reads the scenario the same way.
  EXPECT_EQ(rovsmc("check " + scenario.string()).status, 2);
  EXPECT_EQ(rovsmc("check " + scenario.string() + " --allow-plugin " + kPd).status, 0);
}

TEST(PluginCli, RunStudyAndTuneRunThePlugin) {
  const fs::path dir = fresh_dir("plugin_cli_", "paths");
  const fs::path scenario = pd_scenario(dir);
  const std::string allow = " --allow-plugin " + kPd;
  const auto run = rovsmc("run --scenario " + scenario.string() + allow + " --out " +
                          (dir / "run").string() + " -q");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(contains(read(dir / "run" / "metrics.json"), "\"pd\""));
  EXPECT_FALSE(read(dir / "run" / "pd.csv").empty());

  write_file(dir, "study.yaml",
             "base: pd.yaml\nsamples: 3\nseed: 2\n"
             "vary:\n  controllers.pd.parameters.kp: {uniform: [10, 30]}\n");
  const auto study = rovsmc("study " + (dir / "study.yaml").string() + allow +
                            " --threads 2 --no-plots -q --out " + (dir / "study").string());
  ASSERT_EQ(study.status, 0) << study.output;
  const std::string runs = read(dir / "study" / "runs.csv");
  EXPECT_TRUE(contains(runs, "controllers.pd.parameters.kp")) << runs;
  EXPECT_TRUE(contains(runs, ",pd,ok,")) << runs;
  // Without --allow-plugin the study's base is refused like a scenario.
  EXPECT_EQ(rovsmc("study " + (dir / "study.yaml").string() + " --no-plots -q --out " +
                   (dir / "study2").string())
                .status,
            2);

  write_file(dir, "tune.yaml",
             "base: pd.yaml\ncontroller: pd\n"
             "tune:\n  controllers.pd.parameters.kp: {min: 5, max: 80, scale: log}\n"
             "objective: {metric: tracking_rms.max}\n"
             "optimizer: {algorithm: bobyqa, max_evaluations: 3}\n");
  const auto tune = rovsmc("tune " + (dir / "tune.yaml").string() + allow +
                           " --no-plots -q --out " + (dir / "tune").string());
  ASSERT_EQ(tune.status, 0) << tune.output;
  const std::string tuned = read(dir / "tune" / "tuned.yaml");
  EXPECT_TRUE(contains(tuned, "type: plugin")) << tuned;
  EXPECT_TRUE(contains(tuned, "kp: ")) << tuned;
  // tuned.yaml runs as a scenario (with the plugin allowed).
  const auto rerun = rovsmc("run --scenario " + (dir / "tune" / "tuned.yaml").string() + allow +
                            " --controller pd -q --out " + (dir / "rerun").string());
  EXPECT_EQ(rerun.status, 0) << rerun.output;
}

TEST(PluginCli, ABrokenPluginIsABadInputNamedWhereTheScenarioNamesIt) {
  const fs::path dir = fresh_dir("plugin_cli_", "broken");
  const fs::path scenario = pd_scenario(dir, kMissingUpdate, "{}");
  const auto r = rovsmc("run --scenario " + scenario.string() + " --allow-plugin " +
                        kMissingUpdate + " -q --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "pd.yaml:5:13: controllers.pd.plugin: plugin ")) << r.output;
  EXPECT_TRUE(contains(r.output, "missing symbol rovsmc_plugin_update")) << r.output;
  // A parameter its create refuses: the plugin's own message.
  const fs::path bad = pd_scenario(dir, kPd, "{kp: [1, 2]}");
  const auto p = rovsmc("run --scenario " + bad.string() + " --allow-plugin " + kPd + " -q --out " +
                        (dir / "out2").string());
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "kp: wants one value or four")) << p.output;
}

TEST(PluginCli, ANonFiniteOutputIsTheRunsNumericalFault) {
  const fs::path dir = fresh_dir("plugin_cli_", "fault");
  const fs::path scenario = pd_scenario(dir, kFaulty, "{nan_after: 50}");
  const auto r = rovsmc("run --scenario " + scenario.string() + " --allow-plugin " + kFaulty +
                        " --controller pd -q --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 3) << r.output;
  // Update 51 at 100 Hz: t = 0.5 s.
  EXPECT_TRUE(contains(r.output,
                       "controller 'pd' failed numerically at t = 0.5 s: the plugin's "
                       "output was refused: tau is not finite"))
      << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "pd.partial.csv"));
}

}  // namespace
}  // namespace rovsmc
