// `rovsmc compare`: the controllers it runs (the scenario's, or a preset it lacks), the files it
// writes (those of `rovsmc run`, byte for byte) and the names it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using rovsmc::test::listing;
using rovsmc::test::read;
using rovsmc::test::Result;
using rovsmc::test::rovsmc;

fs::path fresh_dir(const std::string& name) {
  return rovsmc::test::fresh_dir("rovsmc_compare_", name);
}

const std::string kHeavy = std::string("--scenario ") + ROVSMC_SOURCE_DIR +
                           "/scenarios/bluerov2_heavy.yaml --set simulation.duration=20";

TEST(Compare, PresetPidBesideTheScenariosAntsmcTracksTheHeavy) {
  // The Heavy's scenario has no pid: --controller pid adds the preset.
  const fs::path dir = fresh_dir("heavy");
  const Result r =
      rovsmc("compare " + kHeavy + " --controller pid --controller antsmc --no-plots -q --out " +
             dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");  // -q
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"antsmc.csv", "metrics.json", "pid.csv"}));
  const nlohmann::ordered_json m = nlohmann::ordered_json::parse(read(dir / "metrics.json"));
  std::vector<std::string> names;
  for (const auto& [name, c] : m.at("controllers").items()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"pid", "antsmc"}));
  for (const std::string& name : names) {
    const nlohmann::ordered_json& c = m.at("controllers").at(name);
    EXPECT_EQ(c.at("status"), "ok") << name;
    EXPECT_EQ(c.at("simulated_time").get<double>(), 20.0) << name;
  }
  // ArduSub's PID on a Kalman filter tracks the Heavy after settling (t >= 10 s).
  for (const char* dof : {"x", "y", "z", "psi"}) {
    const double rms = m.at("controllers").at("pid").at("tracking_rms").at(dof).get<double>();
    EXPECT_GT(rms, 0.0) << dof;
    EXPECT_LT(rms, 0.02) << dof;
  }
  const std::string header = read(dir / "pid.csv").substr(0, read(dir / "pid.csv").find('\n'));
  EXPECT_EQ(header.rfind("t,x,y,z,psi,", 0), 0u) << header;
  EXPECT_EQ(read(dir / "antsmc.csv").rfind(header + "\n", 0), 0u);

  // The same runs as `rovsmc run` of the scenario with the preset added: the same bytes.
  const fs::path run_dir = fresh_dir("heavy_run");
  const Result run = rovsmc("run " + kHeavy +
                            " --set 'controllers.pid={}' --controller pid --controller antsmc -q "
                            "--out " +
                            run_dir.string());
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* file : {"pid.csv", "antsmc.csv", "metrics.json"}) {
    EXPECT_EQ(read(dir / file), read(run_dir / file)) << file;
  }
}

TEST(Compare, PrintsWhatItWroteAndHowToDrawIt) {
  const fs::path dir = fresh_dir("messages");
  const Result r = rovsmc(
      "compare --set simulation.duration=1 --set simulation.settling_time=0.5 "
      "--controller smc --controller ntsmc --no-plots --out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + (dir / "metrics.json").string()), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rovsmc plot --compare " + dir.string()), std::string::npos) << r.output;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"metrics.json", "ntsmc.csv", "smc.csv"}));
}

struct Refused {
  const char* name;
  std::string arguments;
  std::vector<std::string> expected;  // substrings of the message
};

class CompareRefuses : public testing::TestWithParam<Refused> {};

TEST_P(CompareRefuses, ExitsTwoNamingTheProblemAndWritesNothing) {
  const fs::path dir = fresh_dir(GetParam().name) / "out";
  const Result r =
      rovsmc("compare " + kHeavy + " " + GetParam().arguments + " --out " + dir.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("rovsmc: error: "), std::string::npos) << r.output;
  for (const std::string& text : GetParam().expected) {
    EXPECT_NE(r.output.find(text), std::string::npos) << "missing '" << text << "' in\n"
                                                      << r.output;
  }
  EXPECT_FALSE(fs::exists(dir));
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CompareRefuses,
    testing::Values(
        Refused{"unknown",
                "--controller pdi --controller antsmc",
                {"--controller pdi: neither a controller of", "bluerov2_heavy.yaml nor a preset",
                 "did you mean 'pid'?"}},
        Refused{"unknown_far",
                "--controller antsmc --controller banana",
                {"--controller banana", "allowed: antsmc, ntsmc, smc, pid"}},
        Refused{"none", "", {"--controller: 0 controllers given", "allowed: at least two"}},
        Refused{"single", "--controller pid", {"--controller: 1 controller given", "at least two"}},
        Refused{"duplicate",
                "--controller pid --controller antsmc --controller pid",
                {"--controller pid: given twice", "each controller once"}},
        Refused{"open_loop_preset",
                "--controller open_loop --controller antsmc",
                {"--controller open_loop: the open loop tracks nothing"}},
        Refused{"open_loop_of_the_scenario",
                "--set controllers.still.preset=open_loop --controller still --controller antsmc",
                {"--controller still: an open-loop controller", "tracks nothing"}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
