// A law the host supplies (law.type external: Python's rovsmc.simulate, study and tune with
// controller=...; docs/python.md) has no host on the command line: every command that reads a
// scenario refuses one naming it with exit 2 and a message saying where the law comes from,
// through a scenario, a study's base and a tuning's base alike.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_support.hpp"

namespace rovsmc {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::rovsmc;
using test::write_file;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ExternalLawCli, EveryCommandRefusesAnExternalLawAndSaysItNeedsAHost) {
  const fs::path dir = fresh_dir("external_law_cli_", "refused");
  const fs::path scenario = write_file(dir, "pd.yaml",
                                       "simulation: {duration: 2, settling_time: 1}\n"
                                       "controllers:\n"
                                       "  antsmc: {}\n"
                                       "  pd:\n"
                                       "    law: {type: external}\n"
                                       "    parameters: {kp: 20, kd: [10, 10, 10, 2]}\n"
                                       "    rate_hz: 100\n");
  write_file(dir, "study.yaml",
             "base: pd.yaml\nsamples: 2\n"
             "vary:\n  controllers.pd.parameters.kp: {uniform: [10, 30]}\n");
  write_file(dir, "tune.yaml",
             "base: pd.yaml\ncontroller: pd\n"
             "tune:\n  controllers.pd.parameters.kp: {min: 5, max: 80, scale: log}\n"
             "objective: {metric: tracking_rms.max}\n"
             "optimizer: {algorithm: bobyqa, max_evaluations: 3}\n");
  const std::string s = scenario.string();
  const std::string out = " -q --out " + (dir / "out").string();
  const std::string commands[] = {
      "run --scenario " + s + out,
      "run --scenario " + s + " --controller antsmc" + out,
      "compare --scenario " + s + " --controller antsmc --controller pd --no-plots" + out,
      "paper --scenario " + s + " --no-plots" + out,
      "check " + s,
      "study " + (dir / "study.yaml").string() + " --no-plots" + out,
      "tune " + (dir / "tune.yaml").string() + " --no-plots" + out,
  };
  for (const std::string& command : commands) {
    const auto r = rovsmc(command);
    EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r.output,
                         "pd.yaml:5:17: controllers.pd.law.type: external is a law "
                         "the host program supplies (Python's rovsmc.simulate, "
                         "rovsmc.study or rovsmc.tune with controller=...;"))
        << command << "\n"
        << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "antsmc.csv"));
  // An external law takes no library: a bad input naming the key.
  const fs::path both = write_file(dir, "both.yaml",
                                   "controllers:\n  pd:\n    law: {type: external}\n"
                                   "    plugin: x.so\n");
  const auto r = rovsmc("check " + both.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "controllers.pd.plugin: law.type external takes no library"))
      << r.output;
}

}  // namespace
}  // namespace rovsmc
