// The command line under stress: inputs too large or too deep to parse, runs too long to start,
// runs that blow up numerically, and SIGINT / SIGTERM in the middle of a run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using rovsmc::test::listing;
using rovsmc::test::read;
using rovsmc::test::Result;
using rovsmc::test::rovsmc;
using rovsmc::test::write_file;

fs::path fresh_dir(const std::string& name) {
  return rovsmc::test::fresh_dir("rovsmc_reliability_", name);
}

void expect_contains(const std::string& text, const std::vector<std::string>& parts) {
  for (const std::string& p : parts) {
    EXPECT_NE(text.find(p), std::string::npos) << "missing '" << p << "' in: " << text;
  }
}

// Every line of a CSV is complete: it ends with a newline and has the header's 42 columns.
void expect_complete_rows(const std::string& csv, std::size_t min_rows) {
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "last line truncated";
  std::size_t rows = 0;
  for (std::size_t start = 0; start < csv.size();) {
    const std::size_t end = csv.find('\n', start);
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(std::count(csv.begin() + static_cast<long>(start),
                         csv.begin() + static_cast<long>(end), ','),
              41)
        << "row " << rows;
    start = end + 1;
    ++rows;
  }
  EXPECT_GE(rows, 1 + min_rows);
}

// ---------------------------------------------------------------------------------------------
// Input hardening: refused before any work, exit 2, with the file, the key and the limit.

TEST(Hardening, ScenarioFileOverOneMebibyteIsRefusedUnparsed) {
  const fs::path dir = fresh_dir("big");
  std::string text = "simulation: {duration: 1}\n";
  while (text.size() <= (1u << 20)) text += "# padding padding padding padding padding padding\n";
  const fs::path file = write_file(dir, "big.yaml", text);
  const Result r = rovsmc("run --scenario " + file.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"big.yaml", "more than 1048576 bytes", "allowed: at most 1048576"});
  EXPECT_TRUE(listing(dir / "out").empty());
}

TEST(Hardening, DeeplyNestedYamlIsRefusedNotACrash) {
  const fs::path dir = fresh_dir("deep");
  // Beyond yaml-cpp's own recursion guard (0.7: about 1000 levels; it does not crash) ...
  const fs::path deepest = write_file(
      dir, "deepest.yaml", std::string(100000, '[') + "1" + std::string(100000, ']') + "\n");
  Result r = rovsmc("check " + deepest.string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"deepest.yaml:", "nested too deeply", "at most 32 levels"});
  // ... and within it, but beyond the scenario's limit, with the key path.
  const fs::path deep = write_file(
      dir, "deep.yaml", "reference:\n  amplitude: " + std::string(40, '[') + std::string(40, ']'));
  r = rovsmc("check " + deep.string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"deep.yaml:2:", "reference.amplitude", "nested more than 32 levels"});
  // The same through --set.
  r = rovsmc("scenario --set 'reference.amplitude=" + std::string(5000, '[') + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"--set reference.amplitude=", "nested"});
}

TEST(Hardening, AliasExpansionIsBounded) {
  // "Billion laughs": 9 levels of 10 aliases each would expand to 10^9 values.
  std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  const fs::path dir = fresh_dir("laughs");
  const fs::path file = write_file(dir, "laughs.yaml", text);
  const auto start = std::chrono::steady_clock::now();
  const Result r = rovsmc("check " + file.string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"laughs.yaml:", "more than 100000 values"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(Hardening, StrayCommaThatHangsYamlCppIsRefused) {
  // Found by fuzz_scenario_yaml: yaml-cpp 0.7 loops forever on it, allocating
  // (jbeder/yaml-cpp#1040); tests/fuzz_regressions/scenario_yaml/ has the fuzzer's input.
  const fs::path dir = fresh_dir("comma");
  const fs::path file = write_file(dir, "comma.yaml", ", [a]\n");
  const auto start = std::chrono::steady_clock::now();
  const Result r = rovsmc("check " + file.string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"comma.yaml: invalid YAML", "stray ','"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
  const Result set = rovsmc("scenario --set 'reference.amplitude=, [a]'");
  EXPECT_EQ(set.status, 2) << set.output;
}

TEST(Hardening, TooManyStepsAreRefusedWithTheNumbers) {
  const fs::path dir = fresh_dir("steps");
  // 1e6 s at the paper's 0.2 ms: 5e9 RK4 steps per controller.
  const Result r = rovsmc("run --set simulation.duration=1e6 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  expect_contains(r.output, {"--set simulation.duration=1e6", "simulation.step", "5000000000",
                             "RK4 steps", "at most 1000000000", "--force"});
  EXPECT_TRUE(listing(dir / "out").empty());
  // --force accepts it (checked, not run).
  const fs::path file = write_file(dir, "long.yaml", "simulation: {duration: 1.0e6}\n");
  const Result forced = rovsmc("check --force " + file.string());
  EXPECT_EQ(forced.status, 0) << forced.output;
  expect_contains(forced.output, {"5000000000 RK4 steps"});
}

TEST(Hardening, HugeCsvIsRefusedWithRowsAndBytes) {
  const fs::path dir = fresh_dir("csv");
  const fs::path file = write_file(
      dir, "rows.yaml", "simulation:\n  duration: 100000\n  step: 0.001\n  log_interval: 0.001\n");
  const Result r = rovsmc("check " + file.string());
  EXPECT_EQ(r.status, 2) << r.output;
  // 1e8 steps (within the step limit), a row each: about 80 GB.
  expect_contains(r.output, {"rows.yaml:4:", "simulation.log_interval", "100000001 rows", "85 GB",
                             "at most 2 GB", "simulation.duration"});
  EXPECT_EQ(rovsmc("check --force " + file.string()).status, 0);
}

// ---------------------------------------------------------------------------------------------
// Numerical faults: exit 3, the time, the state and the value named, a valid partial CSV.

struct Fault {
  std::string name;
  std::string settings;  // --set ...
  std::string value;     // in the message: "= nan", "= inf" or a finite runaway value
};

void PrintTo(const Fault& f, std::ostream* os) {
  *os << f.name;
}

class NumericalFault : public ::testing::TestWithParam<Fault> {};

TEST_P(NumericalFault, ExitsThreeWithPartialCsvAndDivergedMetrics) {
  const Fault& f = GetParam();
  const fs::path dir = fresh_dir("fault_" + f.name);
  const Result r = rovsmc(
      "run --controller smc --set simulation.duration=1 --set simulation.settling_time=0.5 " +
      f.settings + " --out " + dir.string());
  EXPECT_EQ(r.status, 3) << r.output;
  expect_contains(r.output,
                  {"controller 'smc' failed numerically at t = ", f.value, "smc.partial.csv"});
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"metrics.json", "smc.partial.csv"}));
  expect_complete_rows(read(dir / "smc.partial.csv"), 1);
  const std::string metrics = read(dir / "metrics.json");
  expect_contains(metrics, {"\"status\": \"diverged\"", "\"fault\"", "\"time\"", "\"state\""});
}

INSTANTIATE_TEST_SUITE_P(
    Cli, NumericalFault,
    ::testing::Values(
        // A disturbance of 1e300 N overflows the first step's arithmetic: inf - inf.
        Fault{"nan", "--set disturbance.amplitude=1e300", "at t = 2e-04 s: eta.x = nan"},
        // An absurd adaptation rate (eq. 41): K grows past the largest double while the
        // saturated thrusters keep the plant bounded. The runaway guard, which would stop it
        // at 5e303 first, is opened to 1e308 to reach the overflow.
        Fault{"infinity",
              "--set simulation.divergence_limit=1e308 --set 'controllers.smc.law.gain={adaptive: "
              "true, rate: 1e308, leakage: 1e-308}'",
              "K.x = inf"},
        // A disturbance of 1e12 N: finite, beyond simulation.divergence_limit = 1e6 in 5 steps.
        Fault{"runaway", "--set disturbance.amplitude=1e12",
              "at t = 0.001 s: nu.u = -4280799433483"}),
    [](const auto& test_info) { return test_info.param.name; });

// ---------------------------------------------------------------------------------------------
// Signals: the run stops at once, keeps its rows as NAME.partial.csv and metrics.partial.json
// ("interrupted"), leaves no temporary and exits 128 + the signal.

pid_t spawn(const std::vector<std::string>& arguments) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string cli = ROVSMC_CLI;
    argv.push_back(cli.data());
    std::vector<std::string> copy = arguments;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(ROVSMC_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

// True once a file whose name starts with `prefix` exists under `dir` (the run's temporary).
bool wait_for_file(const fs::path& dir, const std::string& prefix, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    for (const std::string& name : listing(dir)) {
      if (name.rfind(prefix, 0) == 0) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The exit status, or -1 if the process had to be killed after `limit`.
int wait_exit(pid_t pid, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

void expect_no_temporaries(const fs::path& dir) {
  for (const std::string& name : listing(dir)) {
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
  }
}

TEST(Signals, SigintDuringRunLeavesExplicitlyPartialFiles) {
  const fs::path dir = fresh_dir("sigint_run");
  // 2000 s at 0.2 ms: 10^7 steps, minutes of work; the signal comes long before the end.
  const pid_t pid = spawn({"run", "-q", "--controller", "antsmc", "--set",
                           "simulation.duration=2000", "--out", dir.string()});
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_file(dir, "antsmc.csv.tmp.", std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid, std::chrono::seconds(30)), 130);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"antsmc.partial.csv", "metrics.partial.json"}));
  expect_complete_rows(read(dir / "antsmc.partial.csv"), 1);
  expect_contains(read(dir / "metrics.partial.json"), {"\"status\": \"interrupted\""});
}

TEST(Signals, SigtermDuringPaperLeavesExplicitlyPartialFiles) {
  const fs::path dir = fresh_dir("sigterm_paper");
  const pid_t pid =
      spawn({"paper", "-q", "--set", "simulation.duration=2000", "--out", dir.string()});
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_file(dir / "data", "antsmc.csv.tmp.", std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid, std::chrono::seconds(30)), 143);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"data", "metrics.partial.json"}));
  EXPECT_EQ(listing(dir / "data"), (std::vector<std::string>{"antsmc.partial.csv"}));
  expect_no_temporaries(dir / "data");
  expect_complete_rows(read(dir / "data" / "antsmc.partial.csv"), 1);
  expect_contains(read(dir / "metrics.partial.json"), {"\"status\": \"interrupted\""});
}

TEST(Signals, CompleteRunAfterInterruptedOneRemovesStalePartials) {
  const fs::path dir = fresh_dir("stale");
  fs::create_directories(dir);
  write_file(dir, "smc.partial.csv", "stale\n");
  write_file(dir, "metrics.partial.json", "{}\n");
  const Result r = rovsmc(
      "run -q --controller smc --set simulation.duration=0.1 --set simulation.settling_time=0.05 "
      "--out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"metrics.json", "smc.csv"}));
}

}  // namespace
