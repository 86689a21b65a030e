// `rovsmc study`: byte-identical outputs across threads, shards + merge and MPI ranks; exit
// statuses; interruption.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using rovsmc::test::read;
using rovsmc::test::Result;
using rovsmc::test::rovsmc;
using rovsmc::test::run;

fs::path fresh_dir(const std::string& name) {
  return rovsmc::test::fresh_dir("rovsmc_study_", name);
}

// Eight 1-s samples of two controllers; one key of each distribution, one per DOF, and a
// divergence limit that stops some runs at once.
const std::string kStudy =
    "base: " ROVSMC_SOURCE_DIR
    "/scenarios/paper.yaml\n"
    "set: [simulation.duration=1, simulation.settling_time=0.5]\n"
    "controllers: [antsmc, smc]\n"
    "samples: 8\n"
    "seed: 11\n"
    "vary:\n"
    "  vehicle.mass: {scale_uniform: [0.7, 1.3]}\n"
    "  disturbance.amplitude: {uniform: [0, 0.3], per_dof: true}\n"
    "  vehicle.linear_damping.X_u: {normal: {mean: -11.2, std: 2, min: -15, max: -8}}\n"
    "  simulation.divergence_limit: {choice: [1000000, 1000000, 0.3]}\n"
    "spec: {tracking_rms_max: 0.2, chattering_max: 50000}\n";

fs::path study_file(const fs::path& dir) {
  const fs::path path = dir / "study.yaml";
  std::ofstream(path) << kStudy;
  return path;
}

// thrusters.allocation's numeric keys can be drawn like any other (the field lists' key lookup),
// and the method can be set: two 1-s WLS samples with gamma and the weights drawn.
TEST(StudyCli, AllocationKeysAreDrawn) {
  const fs::path dir = fresh_dir("allocation");
  std::ofstream(dir / "study.yaml")
      << "set: [simulation.duration=1, simulation.settling_time=0.5, "
         "thrusters.allocation.method=wls]\n"
         "controllers: [antsmc]\nsamples: 2\nvary:\n"
         "  thrusters.allocation.gamma: {uniform: [1.0e-12, 1.0e-9]}\n"
         "  thrusters.allocation.dof_weights: {scale_uniform: [0.5, 2], per_dof: true}\n"
         "  thrusters.allocation.thrust_weights: {uniform: [0.5, 2]}\n";
  const Result r = rovsmc("study " + (dir / "study.yaml").string() + " -q --no-plots --out " +
                          (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string runs = read(dir / "out" / "runs.csv");
  const std::string header = runs.substr(0, runs.find('\n'));
  EXPECT_NE(
      header.find("sample,thrusters.allocation.gamma,thrusters.allocation.dof_weights_scale_x"),
      std::string::npos)
      << header;
  EXPECT_NE(header.find(",thrusters.allocation.thrust_weights,controller,"), std::string::npos)
      << header;
  EXPECT_EQ(header.find("allocation_residual"), std::string::npos) << header;
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 3);
  EXPECT_NE(runs.find(",antsmc,ok,"), std::string::npos) << runs;
}

TEST(StudyCli, ThreadsDoNotChangeTheOutputs) {
  const fs::path dir = fresh_dir("threads");
  const fs::path study = study_file(dir);
  ASSERT_EQ(rovsmc("study " + study.string() + " -q --no-plots --threads 1 --out " +
                   (dir / "one").string())
                .status,
            0);
  const Result r = rovsmc("study " + study.string() + " -q --no-plots --threads 2 --out " +
                          (dir / "two").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = read(dir / "one" / "runs.csv");
  EXPECT_EQ(csv, read(dir / "two" / "runs.csv"));
  EXPECT_EQ(read(dir / "one" / "summary.json"), read(dir / "two" / "summary.json"));
  EXPECT_EQ(read(dir / "one" / "summary.md"), read(dir / "two" / "summary.md"));
  // 8 samples x 2 controllers + header; diverged runs recorded, the study went on.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_NE(csv.find(",diverged,"), std::string::npos);
  EXPECT_NE(csv.find(",ok,"), std::string::npos);
  EXPECT_EQ(csv.rfind("sample,vehicle.mass_scale,disturbance.amplitude_x,", 0), 0u);
}

TEST(StudyCli, ShardsMergeIntoTheSameBytes) {
  const fs::path dir = fresh_dir("shards");
  const fs::path study = study_file(dir);
  ASSERT_EQ(
      rovsmc("study " + study.string() + " -q --no-plots --out " + (dir / "all").string()).status,
      0);
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const std::string name = std::string("s") + shard[0];
    const Result r = rovsmc("study " + study.string() + " -q --shard " + shard + " --out " +
                            (dir / name).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  // Order of the shard arguments does not matter.
  const Result r =
      rovsmc("study merge " + (dir / "merged").string() + " " + (dir / "s3").string() + " " +
             (dir / "s1").string() + " " + (dir / "s2").string() + " -q --no-plots");
  ASSERT_EQ(r.status, 0) << r.output;
  // --out DIR, before or after the shards, is the same as DIR_OUT first.
  const Result with_out =
      rovsmc("study merge --out " + (dir / "merged_out").string() + " " + (dir / "s2").string() +
             " " + (dir / "s3").string() + " " + (dir / "s1").string() + " -q --no-plots");
  ASSERT_EQ(with_out.status, 0) << with_out.output;
  const Result out_last =
      rovsmc("study merge " + (dir / "s1").string() + " " + (dir / "s2").string() + " " +
             (dir / "s3").string() + " -q --no-plots --out " + (dir / "merged_last").string());
  ASSERT_EQ(out_last.status, 0) << out_last.output;
  for (const char* f : {"runs.csv", "summary.json", "summary.md"}) {
    EXPECT_EQ(read(dir / "all" / f), read(dir / "merged" / f)) << f;
    EXPECT_EQ(read(dir / "all" / f), read(dir / "merged_out" / f)) << f;
    EXPECT_EQ(read(dir / "all" / f), read(dir / "merged_last" / f)) << f;
  }
  const Result nothing = rovsmc("study merge");
  EXPECT_EQ(nothing.status, 2);
  EXPECT_NE(nothing.output.find("no output directory; give --out DIR"), std::string::npos)
      << nothing.output;
  const Result no_shards = rovsmc("study merge --out " + (dir / "m4").string());
  EXPECT_EQ(no_shards.status, 2);
  EXPECT_NE(no_shards.output.find("no shard directories given"), std::string::npos);
  // A missing or repeated shard is bad input.
  const Result missing = rovsmc("study merge " + (dir / "m2").string() + " " +
                                (dir / "s1").string() + " " + (dir / "s2").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("missing shard(s) 3 of 3"), std::string::npos) << missing.output;
  const Result twice = rovsmc("study merge " + (dir / "m3").string() + " " + (dir / "s1").string() +
                              " " + (dir / "s1").string() + " " + (dir / "s2").string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("given twice"), std::string::npos);
}

// The number of fields of every line of `csv`, once each.
std::set<std::size_t> field_counts(const std::string& csv) {
  std::set<std::size_t> counts;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    counts.insert(static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1);
  }
  return counts;
}

// The empty fields of a runs.csv line.
std::ptrdiff_t empty_fields(const std::string& line) {
  std::ptrdiff_t n = 0;
  for (std::size_t p = 0, comma = 0; comma != std::string::npos; p = comma + 1) {
    comma = line.find(',', p);
    if ((comma == std::string::npos ? line.size() : comma) == p) ++n;
  }
  return n;
}

// A study of `text` run with threads 1 (with figures) and 2, as two shards merged and (with MPI)
// on two ranks: the same bytes every way, every row as many fields as the header, the figures
// drawn, nothing on stderr. Returns the runs.csv.
std::string run_every_way(const fs::path& dir, const std::string& text, bool sweep) {
  const fs::path study = rovsmc::test::write_file(dir, "study.yaml", text);
  const Result one =
      rovsmc("study " + study.string() + " -q --threads 1 --out " + (dir / "one").string());
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_EQ(one.output, "");  // no warning: the figures were drawn
  EXPECT_TRUE(fs::exists(dir / "one" / "figures" / "study_boxplots.png"));
  EXPECT_EQ(fs::exists(dir / "one" / "figures" / "study_sweep.png"), sweep);
  const Result two = rovsmc("study " + study.string() + " -q --no-plots --threads 2 --out " +
                            (dir / "two").string());
  EXPECT_EQ(two.status, 0) << two.output;
  for (const char* shard : {"1/2", "2/2"}) {
    const Result r = rovsmc("study " + study.string() + " -q --shard " + shard + " --out " +
                            (dir / ("s" + std::string(1, shard[0]))).string());
    EXPECT_EQ(r.status, 0) << r.output;
  }
  const Result merged = rovsmc("study merge -q --no-plots --out " + (dir / "merged").string() +
                               " " + (dir / "s2").string() + " " + (dir / "s1").string());
  EXPECT_EQ(merged.status, 0) << merged.output;
#ifdef ROVSMC_MPIEXEC
  // Rank 0 gathers the other rank's rows through read_runs_csv, as merge does.
  const Result mpi =
      run("ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " + std::string(ROVSMC_MPIEXEC) +
          " --allow-run-as-root --oversubscribe -n 2 " + ROVSMC_CLI + " study " + study.string() +
          " -q --no-plots --threads 1 --out " + (dir / "mpi").string());
  EXPECT_EQ(mpi.status, 0) << mpi.output;
  EXPECT_EQ(read(dir / "one" / "runs.csv"), read(dir / "mpi" / "runs.csv"));
#endif
  for (const char* f : {"runs.csv", "summary.json", "summary.md", "thrusters.json"}) {
    EXPECT_EQ(read(dir / "one" / f), read(dir / "two" / f)) << f;
    EXPECT_EQ(read(dir / "one" / f), read(dir / "merged" / f)) << f;
  }
  const std::string csv = read(dir / "one" / "runs.csv");
  EXPECT_EQ(field_counts(csv).size(), 1u) << csv;
  return csv;
}

// scenarios/bluerov2_heavy.yaml's eight thrusters: eight columns per per-thruster metric.
TEST(StudyCli, AHeavyStudyHasEightThrusterColumnsInEveryRow) {
  const fs::path dir = fresh_dir("heavy");
  const std::string csv = run_every_way(dir,
                                        "base: " ROVSMC_SOURCE_DIR
                                        "/scenarios/bluerov2_heavy.yaml\n"
                                        "set: [simulation.duration=0.2, "
                                        "simulation.settling_time=0.1]\n"
                                        "controllers: [antsmc, smc]\nsamples: 2\nvary:\n"
                                        "  disturbance.amplitude: {uniform: [0, 0.2]}\n",
                                        false);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",thrust_total_variation_u8,command_total_variation_u1,"),
            std::string::npos)
      << header;
  EXPECT_EQ(field_counts(csv), (std::set<std::size_t>{55}));  // 49 of POLARIS's + 2 x 3
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
    EXPECT_EQ(empty_fields(line), 1) << line;  // the reason of an ok run; every metric given
  }
  const std::string thrusters = read(dir / "one" / "thrusters.json");
  EXPECT_NE(thrusters.find("\"thruster_columns\": 8"), std::string::npos) << thrusters;
  EXPECT_NE(thrusters.find("\"front_right_horizontal\""), std::string::npos) << thrusters;
}

// The documented sweep over vehicles: POLARIS (5) and the Heavy (8) in one runs.csv.
TEST(StudyCli, AVehicleSweepMixesThrusterCountsInOneHeader) {
  const fs::path dir = fresh_dir("mixed");
  const std::string csv =
      run_every_way(dir,
                    "set: [simulation.duration=0.2, simulation.settling_time=0.1]\n"
                    "controllers: [antsmc, smc]\nsamples: 2\n"
                    "sweep:\n  vehicle: {values: [polaris, bluerov2_heavy]}\n",
                    true);
  EXPECT_EQ(field_counts(csv), (std::set<std::size_t>{55}));
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int polaris = 0, heavy = 0;
  while (std::getline(lines, line)) {
    ASSERT_NE(line.find(",ok,"), std::string::npos) << line;
    // The reason (empty when ok) and, for POLARIS, u6..u8 of both per-thruster metrics.
    const bool is_polaris = line.find(",polaris,") != std::string::npos;
    EXPECT_EQ(empty_fields(line), is_polaris ? 1 + 3 + 3 : 1) << line;
    (is_polaris ? polaris : heavy) += 1;
  }
  EXPECT_EQ(polaris, 4);
  EXPECT_EQ(heavy, 4);
  const std::string thrusters = read(dir / "one" / "thrusters.json");
  EXPECT_NE(thrusters.find("\"value\": \"polaris\""), std::string::npos) << thrusters;
  EXPECT_NE(thrusters.find("\"value\": \"bluerov2_heavy\""), std::string::npos) << thrusters;
}

// The warning of a failed figure gives the script's own message, not a guess at the cause.
TEST(StudyCli, AFailedFigureIsReportedWithTheScriptsOwnMessage) {
  const fs::path dir = fresh_dir("plot_fails");
  const fs::path script = rovsmc::test::write_file(
      dir, "fake_plot.py",
      "import sys\nsys.stderr.write('fake_plot.py: error: bad input: runs.csv:7: something "
      "specific\\n')\nsys.exit(2)\n");
  const fs::path study = study_file(dir);
  const Result r =
      run("ROVSMC_STUDY_PLOT_SCRIPT=" + script.string() + " " + ROVSMC_CLI + " study " +
          study.string() + " -q --samples 1 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output,
            "rovsmc: warning: figures skipped: bad input: runs.csv:7: something specific; "
            "runs.csv and the summaries are complete\n");
  // The study script itself on a runs.csv whose row has a field too many: a column mismatch.
  std::string csv = read(dir / "out" / "runs.csv");
  csv.insert(csv.size() - 1, ",1");
  rovsmc::test::write_file(dir / "out", "runs.csv", csv);
  const Result plot = run("/usr/bin/python3 " ROVSMC_SOURCE_DIR "/python/rovsmc_study_plot.py " +
                          (dir / "out").string());
  EXPECT_EQ(plot.status, 2) << plot.output;
  EXPECT_NE(plot.output.find("rovsmc_study_plot.py: error: column mismatch: " +
                             (dir / "out" / "runs.csv").string() + ":3: the row has "),
            std::string::npos)
      << plot.output;
}

TEST(StudyCli, KeepWorstWritesTheTimeSeriesOfTheWorstRuns) {
  const fs::path dir = fresh_dir("worst");
  const fs::path study = dir / "study.yaml";
  std::ofstream(study) << kStudy << "keep_worst: 2\n";
  const Result r = rovsmc("study " + study.string() + " -q --no-plots --samples 3 --out " +
                          (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = read(dir / "out" / "runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // --samples 3, two controllers
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "out" / "worst")) {
    names.push_back(e.path().filename().string());
    EXPECT_EQ(read(e.path()).rfind("t,x,y,z,psi,", 0), 0u);
  }
  EXPECT_EQ(names.size(), 2u);
}

TEST(StudyCli, BadInputExitsTwoWithTheLocation) {
  const fs::path dir = fresh_dir("bad");
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "samples: 3\nvary:\n  nominal_scale: {uniform: [1.3, 0.7]}\n";
  const Result r = rovsmc("study " + bad.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(bad.string() +
                          ":3:28: vary.nominal_scale.uniform: lo = 1.3 > hi = 0.7; allowed: lo "
                          "<= hi"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(rovsmc("study " + (dir / "none.yaml").string()).status, 2);
  EXPECT_EQ(rovsmc("study").status, 2);
  const fs::path study = study_file(dir);
  EXPECT_EQ(rovsmc("study " + study.string() + " --shard 3/2").status, 2);
  // --samples 0 and -1 are refused alike (0 once silently meant the file's count).
  // So is more than the file's `samples` takes (the same rule: kStudySamples).
  for (const char* n : {"0", "-1", "10000001"}) {
    const Result samples = rovsmc("study " + study.string() + " --samples " + n);
    EXPECT_EQ(samples.status, 2);
    EXPECT_NE(samples.output.find(std::string("--samples ") + n +
                                  ": out of range; allowed: an integer 1..10000000"),
              std::string::npos)
        << samples.output;
  }
  const Result threads = rovsmc("study " + study.string() + " --threads -3");
  EXPECT_EQ(threads.status, 2);
  EXPECT_NE(threads.output.find("--threads -3: out of range; allowed: 0 (every core) or N >= 1"),
            std::string::npos);
}

TEST(StudyCli, ThreadsBeyondWhatHelpsAreClampedAndSaid) {
  const fs::path dir = fresh_dir("clamp");
  const fs::path study = study_file(dir);
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const Result r = rovsmc("study " + study.string() + " --no-plots --samples 1 --threads 100000 " +
                          "--out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rovsmc: note: --threads 100000 clamped to 1 (" +
                          std::to_string(hardware) + " hardware threads, 1 samples to run)"),
            std::string::npos)
      << r.output;
  const Result quiet =
      rovsmc("study " + study.string() + " -q --no-plots --samples 1 --threads 100000 --out " +
             (dir / "quiet").string());
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.output, "");
  EXPECT_EQ(read(dir / "out" / "runs.csv"), read(dir / "quiet" / "runs.csv"));
}

// SIGTERM stops the runs in flight, not only the launching of new ones: the model-error study's
// 3000 runs of 50 s each (minutes) stop within a fraction of a second of the signal, whatever
// --threads asked for, with the stopped runs marked interrupted.
TEST(StudyCli, SigtermStopsTheRunsInFlightAtOnce) {
  const fs::path dir = fresh_dir("sigterm");
  const auto start = std::chrono::steady_clock::now();
  const Result r = run("timeout --preserve-status -s TERM 1.5 " + std::string(ROVSMC_CLI) +
                       " study " ROVSMC_SOURCE_DIR
                       "/studies/model_error.yaml --no-plots "
                       "--threads 100000 --out " +
                       (dir / "out").string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 143) << r.output;
  EXPECT_LT(seconds, 2.5) << r.output;
  EXPECT_NE(r.output.find("--threads 100000 clamped to"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of the samples in flight stopped (status interrupted)"),
            std::string::npos)
      << r.output;
  const std::string csv = read(dir / "out" / "runs.partial.csv");
  EXPECT_NE(csv.find(",interrupted,stopped at t = "), std::string::npos);
  EXPECT_NE(read(dir / "out" / "summary.partial.json").find("\"partial\": true"),
            std::string::npos);
}

TEST(StudyCli, SigintLeavesAnExplicitPartialStudy) {
  const fs::path dir = fresh_dir("sigint");
  const fs::path study = study_file(dir);
  const fs::path out = dir / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // 4000 samples: far more than can finish before the signal.
    const std::string o = out.string(), s = study.string();
    execl(ROVSMC_CLI, ROVSMC_CLI, "study", s.c_str(), "-q", "--no-plots", "--threads", "2",
          "--samples", "4000", "--out", o.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out / "runs.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const std::string csv = read(out / "runs.partial.csv");
  const std::string json = read(out / "summary.partial.json");
  EXPECT_NE(json.find("\"partial\": true"), std::string::npos);
  EXPECT_NE(json.find("\"runs_total\": 8000"), std::string::npos);
  // Every run done, and those in flight (at most a sample of two per thread) interrupted.
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  std::ptrdiff_t stopped = 0;
  for (std::size_t p = csv.find(",interrupted,"); p != std::string::npos;
       p = csv.find(",interrupted,", p + 1)) {
    ++stopped;
  }
  EXPECT_GT(rows - stopped, 0);
  EXPECT_LT(rows, 8000);
  EXPECT_LE(stopped, 4);
  EXPECT_NE(json.find("\"runs_done\": " + std::to_string(rows - stopped) + ","), std::string::npos);
  EXPECT_NE(read(out / "summary.partial.md").find("PARTIAL"), std::string::npos);
}

// GNU timeout signals the command and then its process group: two SIGTERMs a fraction of a
// millisecond apart are one request (stop, write the partial study), not a second signal that
// kills. (Three tries: before the fix, about one in three such pairs killed the study.)
TEST(StudyCli, ASignalSentTwiceAtOnceIsOneRequest) {
  const fs::path dir = fresh_dir("twice");
  const fs::path study = study_file(dir);
  for (int attempt = 0; attempt < 3; ++attempt) {
    const fs::path out = dir / ("out" + std::to_string(attempt));
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string o = out.string(), s = study.string();
      execl(ROVSMC_CLI, ROVSMC_CLI, "study", s.c_str(), "-q", "--no-plots", "--samples", "4000",
            "--out", o.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(pid, SIGTERM);
    std::this_thread::sleep_for(std::chrono::microseconds(300));  // delivered apart, not merged
    kill(pid, SIGTERM);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 143);
    EXPECT_TRUE(fs::exists(out / "runs.partial.csv"));
    EXPECT_TRUE(fs::exists(out / "summary.partial.json"));
  }
}

#ifdef ROVSMC_MPIEXEC
TEST(StudyCli, MpiRanksGiveTheSameBytes) {
  const fs::path dir = fresh_dir("mpi");
  const fs::path study = study_file(dir);
  ASSERT_EQ(rovsmc("study " + study.string() + " -q --no-plots --threads 1 --out " +
                   (dir / "single").string())
                .status,
            0);
  for (const char* n : {"1", "2"}) {
    const Result r =
        // Open MPI's runtime leaks at exit, in plugins it has unloaded by then, so that
        // LeakSanitizer can neither attribute nor suppress it: no leak check under mpiexec
        // (memory errors and undefined behaviour still stop the ranks; preset asan).
        run("ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " + std::string(ROVSMC_MPIEXEC) +
            " --allow-run-as-root --oversubscribe -n " + n + " " + ROVSMC_CLI + " study " +
            study.string() + " -q --no-plots --threads 1 --out " +
            (dir / (std::string("mpi") + n)).string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"runs.csv", "summary.json", "summary.md"}) {
      EXPECT_EQ(read(dir / "single" / f), read(dir / (std::string("mpi") + n) / f)) << n << f;
    }
  }
}
#endif

}  // namespace
