// `rovsmc tune`: byte-identical outputs for any --threads (the seconds column aside), tuned.yaml
// reproducing the best evaluation's nominal metrics under `rovsmc run`, exit status 2 for a bad
// tuning file, SIGINT keeping the best so far as tuned.partial.yaml.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using rovsmc::test::read;
using rovsmc::test::rovsmc;

fs::path fresh_dir(const std::string& name) {
  return rovsmc::test::fresh_dir("rovsmc_tune_", name);
}

// ANTSMC's adaptation rate and NTSMC-style boundary layer on the BlueROV2 Heavy (a built-in
// vehicle named by the base scenario), 3-s runs, three samples of model error and three
// held-out ones.
std::string tuning(const std::string& algorithm, int evaluations, double duration = 3) {
  return "base: " ROVSMC_SOURCE_DIR
         "/scenarios/bluerov2_heavy.yaml\n"
         "set: [simulation.duration=" +
         std::to_string(duration) +
         ", simulation.settling_time=1]\n"
         "controller: antsmc\n"
         "tune:\n"
         "  controllers.antsmc.law.gain.rate: {min: 0.5, max: 50, scale: log}\n"
         "  controllers.antsmc.law.boundary_layer: {min: 0.001, max: 0.5, scale: log, start: "
         "0.01}\n"
         "samples:\n"
         "  count: 3\n"
         "  held_out: 3\n"
         "  seed: 4\n"
         "  vary:\n"
         "    vehicle.mass: {scale_uniform: [0.7, 1.3]}\n"
         "    vehicle.linear_damping.X_u: {scale_uniform: [0.7, 1.3]}\n"
         "objective:\n"
         "  - {metric: tau_total_variation.sum, aggregate: mean}\n"
         "  - {metric: control_energy, aggregate: p90, weight: 0.01}\n"
         "constraints:\n"
         "  - {metric: tracking_rms.max, aggregate: p90, max: 0.05}\n"
         "optimizer: {algorithm: " +
         algorithm + ", max_evaluations: " + std::to_string(evaluations) + "}\n";
}

fs::path write(const fs::path& dir, const std::string& text) {
  return rovsmc::test::write_file(dir, "tuning.yaml", text);
}

// history.csv without its last column (seconds, wall time).
std::string without_seconds(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

TEST(TuneCli, ThreadsDoNotChangeTheOutputs) {
  const fs::path dir = fresh_dir("threads");
  const fs::path file = write(dir, tuning("crs2", 6));
  for (const char* threads : {"1", "3"}) {
    const auto r = rovsmc("tune " + file.string() + " -q --no-plots --threads " + threads +
                          " --out " + (dir / threads).string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output, "");
  }
  for (const char* name : {"summary.json", "summary.md", "tuned.yaml"}) {
    EXPECT_EQ(read(dir / "1" / name), read(dir / "3" / name)) << name;
  }
  const std::string one = read(dir / "1" / "history.csv");
  EXPECT_EQ(without_seconds(one), without_seconds(read(dir / "3" / "history.csv")));
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 1 + 6);  // header + the budget
  EXPECT_EQ(one.substr(0, one.find('\n')),
            "evaluation,controllers.antsmc.law.gain.rate,controllers.antsmc.law.boundary_layer,"
            "objective,score,feasible,failed,successes,best,mean(tau_total_variation.sum),"
            "p90(control_energy),p90(tracking_rms.max),seconds");
}

// `rovsmc run --scenario DIR/tuned.yaml` gives the metrics summary.json reports for the best
// values on the base scenario, exactly.
TEST(TuneCli, TunedScenarioReproducesTheBestEvaluation) {
  const fs::path dir = fresh_dir("tuned");
  const fs::path file = write(dir, tuning("bobyqa", 5));
  auto r = rovsmc("tune " + file.string() + " --max-evaluations 4 --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("4 evaluations (stopped: max_evaluations)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("held-out success rate: "), std::string::npos) << r.output;
  for (const char* png : {"tune_convergence.png", "tune_before_after.png"}) {
    EXPECT_GT(fs::file_size(dir / "out" / "figures" / png), 10000u) << png;
  }
  r = rovsmc("run --scenario " + (dir / "out" / "tuned.yaml").string() +
             " --controller antsmc -q --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto summary = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  const auto metrics = nlohmann::json::parse(read(dir / "run" / "metrics.json"));
  const auto& best = summary["nominal"]["best"];
  const auto& run = metrics["controllers"]["antsmc"];
  ASSERT_EQ(best["status"], "ok");
  int compared = 0;
  for (const auto& m : summary["metric_schema"]) {
    const std::string name = m["name"];
    // A metric metrics.json leaves out (the allocation ones of a pseudoinverse run) is left
    // out of the summary too.
    ASSERT_EQ(best.contains(name), run.contains(name)) << name;
    if (!run.contains(name)) continue;
    EXPECT_EQ(best[name].dump(), run[name].dump()) << name;
    ++compared;
  }
  EXPECT_GT(compared, 10);
  EXPECT_FALSE(run.contains("allocation_residual_rms"));
  EXPECT_FALSE(summary["tuning_samples"]["best"]["medians"].contains("allocation_residual_rms"))
      << summary["tuning_samples"]["best"].dump();
  // The tuned values are in the file, and the best differs from the start.
  const std::string yaml = read(dir / "out" / "tuned.yaml");
  EXPECT_NE(yaml.find("#   controllers.antsmc.law.boundary_layer="), std::string::npos);
  EXPECT_EQ(summary["evaluations"], 4);
  EXPECT_FALSE(summary["partial"]);
  EXPECT_TRUE(summary["held_out_samples"].is_object());
}

TEST(TuneCli, BadTuningFilesExitTwoNamingTheKey) {
  const fs::path dir = fresh_dir("bad");
  const std::string good = tuning("bobyqa", 3);
  struct Case {
    std::string from, to, expected;
  };
  const Case cases[] = {
      {"optimizer:", "optimiser:",
       "tuning.yaml:19:1: optimiser: unknown key; did you mean "
       "'optimizer'?"},
      {"{min: 0.5, max: 50,", "{min: 50, max: 0.5,",
       "tune.controllers.antsmc.law.gain.rate.max: max = 0.5 is not above min = 50"},
      {"controllers.antsmc.law.gain.rate:", "controllers.antsmc.observer.gamma2.adaptive:",
       "tune.controllers.antsmc.observer.gamma2.adaptive: the base scenario's value is not a "
       "number"},
      {"metric: control_energy", "metric: energy", "objective[1].metric: no metric 'energy'"},
      {"algorithm: bobyqa", "algorithm: simplex", "optimizer.algorithm: unknown algorithm"},
      {"metric: tracking_rms.max", "metric: tracking_rms.yaw",
       "constraints[0].metric: 'tracking_rms' has no part 'yaw'"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const auto r = rovsmc("tune " + write(dir, text).string() + " --out " + (dir / "o").string());
    EXPECT_EQ(r.status, 2) << c.to << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_NE(r.output.find((dir / "tuning.yaml").string() + ":"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "tuned.yaml"));
  // The file's optimizer.max_evaluations's range, and its text (the key table's).
  for (const char* n : {"0", "-1", "1000001"}) {
    const auto r = rovsmc("tune " + write(dir, good).string() + " --max-evaluations " + n);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--max-evaluations " + std::string(n) +
                            ": out of range; allowed: an integer 1..1000000"),
              std::string::npos)
        << r.output;
  }
}

// The warning of a failed figure gives the script's own message, not a guess at the cause.
TEST(TuneCli, AFailedFigureIsReportedWithTheScriptsOwnMessage) {
  const fs::path dir = fresh_dir("plot_fails");
  const fs::path script = rovsmc::test::write_file(
      dir, "fake_plot.py",
      "import sys\nsys.stderr.write('fake_plot.py: error: cannot write figures/x.png: no space "
      "left\\n')\nsys.exit(3)\n");
  const fs::path file = write(dir, tuning("bobyqa", 4, 2));
  const rovsmc::test::Result r =
      rovsmc::test::run("ROVSMC_TUNE_PLOT_SCRIPT=" + script.string() + " " + ROVSMC_CLI + " tune " +
                        file.string() + " -q --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output,
            "rovsmc: warning: figures skipped: cannot write figures/x.png: no space left; "
            "tuned.yaml, history.csv and the summaries are complete\n");
  EXPECT_TRUE(fs::exists(dir / "out" / "tuned.yaml"));
}

TEST(TuneCli, KeysPrintTheTableOfDocsTuning) {
  const auto r = rovsmc("tune --keys");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string doc = read(fs::path(ROVSMC_SOURCE_DIR) / "docs" / "tuning.md");
  EXPECT_NE(doc.find(r.output), std::string::npos)
      << "docs/tuning.md's key table is not `rovsmc tune --keys`'s output";
}

TEST(TuneCli, SigintKeepsTheBestSoFarAsPartial) {
  const fs::path dir = fresh_dir("sigint");
  // Short runs, so that evaluations are done within the wait even under a sanitizer on a busy
  // machine (the held-out start and a few tuning evaluations); a budget it never reaches.
  const fs::path file = write(dir, tuning("direct_l", 100000, 2));
  const fs::path out = dir / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string o = out.string(), f = file.string();
    execl(ROVSMC_CLI, ROVSMC_CLI, "tune", f.c_str(), "-q", "--no-plots", "--threads", "2", "--out",
          o.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5000));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out / "tuned.yaml"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const std::string yaml = read(out / "tuned.partial.yaml");
  EXPECT_EQ(yaml.rfind("# PARTIAL: `rovsmc tune` was interrupted after ", 0), 0u) << yaml;
  const auto summary = nlohmann::json::parse(read(out / "summary.partial.json"));
  EXPECT_TRUE(summary["partial"]);
  EXPECT_EQ(summary["stop_reason"], "interrupted");
  EXPECT_GE(summary["evaluations"].get<int>(), 1);
  EXPECT_NE(read(out / "summary.partial.md").find("PARTIAL"), std::string::npos);
  // The partial scenario runs.
  const auto r = rovsmc("check " + (out / "tuned.partial.yaml").string());
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
