// The tuner (src/tune.hpp): a problem whose optimum a fine sweep brackets, found by a local and
// a global NLopt algorithm; the budget; failed samples as finite penalties; determinism across
// thread counts; the tuning file's validation.
#include "tune.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace rovsmc {
namespace {

// NTSMC's boundary layer Delta on the paper's vehicle, 12-s runs (the metrics after 6 s), two
// samples of +-20 % mass and a disturbance amplitude. On these runs, for Delta from 0.05 up,
// the chattering index falls and the tracking RMS rises with Delta (the sweep below checks
// it), so "least chattering subject to tracking RMS <= 3 mm" binds at one Delta*.
std::string problem(const std::string& algorithm, const std::string& handling,
                    const std::string& extra = "") {
  return "base: " ROVSMC_SOURCE_DIR
         "/scenarios/paper.yaml\n"
         "set: [simulation.duration=12, simulation.settling_time=6]\n"
         "controller: ntsmc\n"
         "tune:\n"
         "  controllers.ntsmc.law.boundary_layer: {min: 0.05, max: 1, scale: log, start: 0.06}\n"
         "samples:\n"
         "  count: 2\n"
         "  seed: 5\n"
         "  vary:\n"
         "    vehicle.mass: {scale_uniform: [0.8, 1.2]}\n"
         "    disturbance.amplitude: {uniform: [0.05, 0.15]}\n"
         "objective: {metric: tau_total_variation.sum}\n"
         "constraints:\n"
         "  - {metric: tracking_rms.max, aggregate: max, max: 0.003}\n"
         "constraint_handling: " +
         handling + "\noptimizer: {algorithm: " + algorithm + ", max_evaluations: 40}\n" + extra;
}

TuneOptions threads(int n) {
  TuneOptions o;
  o.threads = n;
  return o;
}

Tuning parse(const std::string& text) {
  return parse_tuning(text, "test.yaml", ".");
}

struct Bracket {
  double feasible = 0.0;    // the largest feasible grid Delta
  double below = 0.0;       // the grid point before it
  double infeasible = 0.0;  // the next one, infeasible
  double objective = 0.0;   // at `feasible`
};

// A fine log grid of Delta (ratio 1.05): feasibility switches once, from feasible to not, and
// the chattering index falls all along.
Bracket sweep(const Tuning& t) {
  std::vector<double> grid;
  for (double d = 0.05; d <= 1.0; d *= 1.05) grid.push_back(d);
  std::vector<Evaluation> e;
  for (const double d : grid) e.push_back(evaluate(t, {d}, t.tuning_samples(), 2, 1.0));
  Bracket b;
  int switches = 0;
  for (std::size_t i = 1; i < grid.size(); ++i) {
    EXPECT_LT(e[i].objective, e[i - 1].objective) << "chattering not falling at " << grid[i];
    if (e[i - 1].feasible && !e[i].feasible) {
      ++switches;
      b = {grid[i - 1], grid[i >= 2 ? i - 2 : 0], grid[i], e[i - 1].objective};
    }
    EXPECT_FALSE(!e[i - 1].feasible && e[i].feasible) << "feasible again at " << grid[i];
  }
  EXPECT_EQ(switches, 1);
  EXPECT_TRUE(e.front().feasible);
  return b;
}

TEST(Tune, LocalAndGlobalAlgorithmsFindTheBindingConstraint) {
  const Tuning cobyla = parse(problem("cobyla", "optimizer"));
  const Bracket b = sweep(cobyla);
  ASSERT_GT(b.infeasible, 0.0);
  // The tolerance: within one grid step (5 %) of the sweep's bracket, and feasible.
  for (const Tuning& t :
       {cobyla, parse(problem("direct_l", "penalty")), parse(problem("bobyqa", "penalty"))}) {
    const TuneResult r = tune(t, threads(2));
    const Evaluation& best = r.history[r.best];
    SCOPED_TRACE(t.algorithm->name);
    EXPECT_TRUE(best.feasible);
    EXPECT_GE(best.values[0], b.below);
    EXPECT_LT(best.values[0], b.infeasible);
    EXPECT_LE(best.objective, b.objective * 1.1);
    EXPECT_LE(static_cast<std::int64_t>(r.history.size()), 40);
  }
}

TEST(Tune, BudgetIsRespected) {
  Tuning t = parse(problem("direct_l", "penalty"));
  TuneOptions o;
  o.threads = 2;
  o.max_evaluations = 5;
  int calls = 0;
  o.on_evaluation = [&](const Evaluation&, const Evaluation&) { ++calls; };
  const TuneResult r = tune(t, o);
  EXPECT_EQ(r.history.size(), 5u);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(r.stop_reason, "max_evaluations");
  EXPECT_EQ(r.history.front().values, t.start());  // evaluation 1 is the start
}

// max_time: checked before each evaluation; the number done depends on the machine.
TEST(Tune, TimeBudgetIsRespected) {
  std::string text = problem("crs2", "penalty");
  const std::string optimizer = "optimizer: {algorithm: crs2, max_evaluations: 40}";
  text.replace(text.find(optimizer), optimizer.size(),
               "optimizer: {algorithm: crs2, max_evaluations: 100000, max_time: 0.5, "
               "x_tolerance: 0}");
  const auto start = std::chrono::steady_clock::now();
  const TuneResult r = tune(parse(text), threads(2));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.stop_reason, "max_time");
  EXPECT_GE(r.history.size(), 1u);
  EXPECT_LT(r.history.size(), 100000u);
  double in_evaluations = 0.0;
  for (const Evaluation& e : r.history) in_evaluations += e.seconds;
  // The last evaluation started before 0.5 s; the held-out set is empty, the two nominal runs
  // are 12-s runs.
  EXPECT_LT(in_evaluations - r.history.back().seconds, 0.5);
  EXPECT_LT(seconds, 10.0);
}

TEST(Tune, ThreadCountDoesNotChangeTheResult) {
  const Tuning t = parse(problem("crs2", "penalty"));
  TuneOptions one = threads(1), two = threads(2);
  one.max_evaluations = two.max_evaluations = 8;
  const TuneResult a = tune(t, one), b = tune(t, two);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].values, b.history[i].values);
    EXPECT_EQ(a.history[i].score, b.history[i].score);
  }
  EXPECT_EQ(history_csv(t, a).size(), history_csv(t, b).size());
  EXPECT_EQ(tune_summary_json(t, a), tune_summary_json(t, b));
}

// A divergence limit that stops one sample in two: a finite penalty, no exception.
TEST(Tune, DivergingSampleIsAFinitePenalty) {
  const std::string text = "base: " ROVSMC_SOURCE_DIR
                           "/scenarios/paper.yaml\n"
                           "set: [simulation.duration=2, simulation.settling_time=1]\n"
                           "controller: smc\n"
                           "tune: {controllers.smc.law.gain: {min: 1, max: 10}}\n"
                           "samples:\n"
                           "  count: 6\n"
                           "  vary: {simulation.divergence_limit: {choice: [1000000, 0.05]}}\n"
                           "objective: {metric: control_energy}\n"
                           "failure_penalty: 500\n"
                           "optimizer: {algorithm: subplex, max_evaluations: 4}\n";
  const Tuning t = parse(text);
  const TuneResult r = tune(t, threads(2));
  ASSERT_EQ(r.history.size(), 4u);
  for (const Evaluation& e : r.history) {
    EXPECT_GT(e.failed, 0);
    EXPECT_LT(e.failed, 6);
    EXPECT_FALSE(e.feasible);
    EXPECT_TRUE(std::isfinite(e.score));
    const double fraction = static_cast<double>(e.failed) / 6.0;
    EXPECT_NEAR(e.score, e.objective / r.normalization + 500 * fraction, 1e-12 * e.score);
    for (const SampleOutcome& s : e.samples) {
      if (!s.ok) {
        EXPECT_NE(s.reason.find("diverged"), std::string::npos) << s.reason;
      }
    }
  }
}

TEST(Tune, MetricSelectorsReadTheTypedMetrics) {
  std::string text = problem("bobyqa", "penalty");
  const std::string constraint = "  - {metric: tracking_rms.max, aggregate: max, max: 0.003}\n";
  text.replace(text.find(constraint), constraint.size(),
               "  - {metric: tracking_rms.psi, max: 1}\n"
               "  - {metric: thrust_total_variation.u3, max: 1}\n"
               "  - {metric: final_gain.mean, aggregate: p90, max: 1}\n");
  const Tuning t = parse(text);
  Metrics m;
  m.tracking_rms << 1, 2, 3, 4;
  m.thrust_total_variation[2] = 7;
  m.final_gain << 1, 1, 1, 5;
  ASSERT_EQ(t.constraints.size(), 3u);
  EXPECT_EQ(t.constraints[0].metric.value(m), 4);
  EXPECT_EQ(t.constraints[1].metric.value(m), 7);
  EXPECT_EQ(t.constraints[2].metric.value(m), 2);
  EXPECT_EQ(t.constraints[2].aggregate.of({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}), 10);
  EXPECT_EQ(t.objective[0].metric.value(m), m.tau_total_variation.sum());
}

// ---------------------------------------------------------------------------------------------
// Validation: each message names the file, the line, the key and what is allowed.

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const TuningError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(TuneFile, BadFilesNameTheKey) {
  const std::string good = problem("cobyla", "optimizer");
  EXPECT_EQ(error_of(good), "(no error)");
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"samples:", "sample:", "test.yaml:6:1: sample: unknown key; did you mean 'samples'?"},
      {"{min: 0.05, max: 1,", "{min: 1, max: 0.05,",
       "test.yaml:5:55: tune.controllers.ntsmc.law.boundary_layer.max: max = 0.05 is not above "
       "min = 1; allowed: min < max"},
      {"controllers.ntsmc.law.boundary_layer:", "controllers.ntsmc.law.boundary_lyer:",
       "test.yaml:5:3: tune.controllers.ntsmc.law.boundary_lyer: no scenario key "
       "'controllers.ntsmc.law.boundary_lyer'; did you mean 'boundary_layer'?"},
      {"controllers.ntsmc.law.boundary_layer: {min: 0.05, max: 1, scale: log, start: 0.06}",
       "controllers.antsmc.observer.gamma2.adaptive: {min: 0, max: 1}",
       "test.yaml:5:3: tune.controllers.antsmc.observer.gamma2.adaptive: the base scenario's value "
       "is not a number or "
       "a list of 4 numbers; only numeric keys can be tuned"},
      {"metric: tau_total_variation.sum", "metric: tau_total_variaton.sum",
       "test.yaml:12:21: objective.metric: no metric 'tau_total_variaton'; did you mean "
       "'tau_total_variation'?"},
      {"algorithm: cobyla", "algorithm: cobila",
       "test.yaml:16:24: optimizer.algorithm: unknown algorithm 'cobila' (did you mean "
       "'cobyla'?); allowed: bobyqa, cobyla, subplex, nelder_mead, direct_l, crs2, isres"},
      {"metric: tracking_rms.max", "metric: tracking_rms.roll",
       "test.yaml:14:14: constraints[0].metric: 'tracking_rms' has no part 'roll'; allowed: x, y, "
       "z, psi, sum, max, mean"},
      {"metric: tracking_rms.max", "metric: tracking_error.max",
       "test.yaml:14:14: constraints[0].metric: no metric 'tracking_error'; allowed: tracking_rms"},
      {"algorithm: cobyla", "algorithm: bobyqa",
       "constraint_handling: optimizer: bobyqa takes no constraints; allowed: penalty, or "
       "optimizer.algorithm cobyla or isres"},
      // The number keys: the key table's range and allowed text.
      {"max_evaluations: 40", "max_evaluations: 40.5",
       "test.yaml:16:49: optimizer.max_evaluations: 40.5 is out of range; allowed: an integer "
       "1..1000000"},
      {"  count: 2\n", "  count: 0\n",
       "test.yaml:7:10: samples.count: 0 is out of range; allowed: an integer 1..100000"},
      {"  seed: 5\n", "  seed: 5\n  held_out: -1\n",
       "test.yaml:9:13: samples.held_out: -1 is out of range; allowed: an integer 0..1000000"},
      {"max_evaluations: 40", "max_evaluations: 40, x_tolerance: 1",
       "optimizer.x_tolerance: 1 is out of range; allowed: 0 <= x_tolerance < 1"},
      {"scale: log, start: 0.06", "scale: log, start: 2",
       "tune.controllers.ntsmc.law.boundary_layer.start: start 2 is outside [min, max]; "
       "allowed: [0.05, 1]"},
      {"aggregate: max, max: 0.003", "aggregate: p101, max: 0.003",
       "constraints[0].aggregate: 'p101' is not an aggregate"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(replaced(good, c.from, c.to));
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << c.to << "\n  got: " << message << "\n  expected: " << c.expected;
  }
}

TEST(TuneFile, KeyTableIsTheDeclaration) {
  const std::string table = tuning_keys_markdown();
  for (const TuningKeyInfo& k : tuning_keys()) {
    EXPECT_NE(table.find("| `" + std::string(k.path) + "` |"), std::string::npos) << k.path;
    // A number key is read by its entry: both its range and where it goes, or neither.
    EXPECT_EQ(k.accepts == nullptr, k.set == nullptr) << k.path;
    // Its default is a default Tuning's (but samples.count's, which depends on vary), and
    // `get` reads the member `set` writes.
    EXPECT_EQ(k.get == nullptr, k.set == nullptr || k.path == "samples.count") << k.path;
    if (k.get == nullptr) continue;
    const double fallback = k.get(Tuning{});
    for (const double v : {2.0, 0.5, 3.0}) {
      if (!k.accepts(v) || v == fallback) continue;
      Tuning t;
      k.set(t, v);
      EXPECT_EQ(k.get(t), v) << k.path;
      break;
    }
  }
  EXPECT_EQ(max_evaluations_key().path, "optimizer.max_evaluations");
}

}  // namespace
}  // namespace rovsmc
