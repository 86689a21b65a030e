// `rovsmc tune`: a controller's gains tuned against a specification over many perturbed
// vehicles (docs/tuning.md). Internal to the CLI and the tests (library rovsmc_tune, linked with
// NLopt; not installed).
//
// A tuning file names a base scenario (with fixed overrides), the controller, the keys to tune
// (bounds, linear or log scale, one shared value or four per DOF), the samples it is judged on
// (the study file's draw syntax, drawn once from a seed: common random numbers), a separate
// held-out set, the objective and constraints (metrics of metrics.json aggregated over the
// samples) and the optimizer (NLopt, a budget and a seed). Every evaluation runs every sample
// (run_samples: any thread count, the same result); the optimizer sees a deterministic score.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/metrics.hpp"
#include "rovsmc/study.hpp"

namespace rovsmc {

/// A tuning file that cannot be read or is invalid; the message names file:line:column, the key
/// and what is allowed.
class TuningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Tuning;

/// A key of the tuning file, declared once: check_keys, the messages and the key table of
/// docs/tuning.md (tuning_keys_markdown) are made from this list; so is the reading of each
/// number key (its range, its message's allowed text and where it goes: `accepts`, `set`).
struct TuningKeyInfo {
  /// "optimizer.algorithm"; KEY stands for a tuned scenario key, and objective.X and
  /// constraints.X are the keys of each term or constraint.
  std::string_view path;
  std::string_view fallback;  ///< the default ("" when required)
  std::string_view allowed;
  std::string_view description;
  /// A number key of the file itself (not a term's): the values it takes, and where it goes.
  bool (*accepts)(double) = nullptr;
  void (*set)(Tuning&, double) = nullptr;
  /// Where set but for samples.count (its default depends on samples.vary): the value, of
  /// which a default Tuning's (the struct's in-class default) is the key's default; `fallback`
  /// is then only a note after it in the table ("(none)"), or empty.
  double (*get)(const Tuning&) = nullptr;
};
std::span<const TuningKeyInfo> tuning_keys();
/// optimizer.max_evaluations's entry (`rovsmc tune --max-evaluations` takes what it takes).
const TuningKeyInfo& max_evaluations_key();
/// The table of every tuning file key (docs/tuning.md, `rovsmc tune --keys`).
std::string tuning_keys_markdown();

/// One scenario key being tuned.
struct TunedKey {
  enum class Scale { kLinear, kLog };
  std::string key;  ///< scenario key path, as for --set
  double min = 0.0, max = 1.0;
  Scale scale = Scale::kLinear;
  bool per_dof = false;       ///< four values (x, y, z, psi); else one for all four DOF
  std::vector<double> start;  ///< 1 value, or 4 when per_dof
  int size() const { return per_dof ? 4 : 1; }
};

/// A number taken from a run's Metrics: a scalar metric, one component of a per-DOF or
/// per-thruster metric, or their sum, max or mean ("tracking_rms.max").
struct MetricSelector {
  enum class Reduce { kScalar, kComponent, kSum, kMax, kMean };
  std::string text;  ///< as written
  const MetricInfo* metric = nullptr;
  Reduce reduce = Reduce::kScalar;
  std::size_t component = 0;  ///< kComponent
  double value(const Metrics& m) const;
};

/// How the values of the samples become one number.
struct Aggregate {
  enum class Kind { kMean, kMax, kPercentile };
  Kind kind = Kind::kMean;
  double percentile = 50.0;  ///< kPercentile: p in [0, 100] (p90: the 90th percentile)
  std::string text() const;  ///< "mean", "max", "p90"
  /// NaN when `values` is empty.
  double of(std::vector<double> values) const;
};

struct ObjectiveTerm {
  MetricSelector metric;
  Aggregate aggregate;  ///< default mean
  double weight = 1.0;
};

/// aggregate(metric over the samples) <= max.
struct Constraint {
  MetricSelector metric;
  Aggregate aggregate{Aggregate::Kind::kMax};
  double max = 0.0;
  /// The normalized violation of an aggregate: (a - max) / |max| (a - max when max = 0); 1
  /// when `a` is NaN (no sample ok). <= 0 holds.
  double violation(double aggregate_value) const;
};

/// An NLopt algorithm by its name in the tuning file.
struct TuningAlgorithm {
  std::string_view name;  ///< "bobyqa", "direct_l", ...
  int nlopt;              ///< nlopt::algorithm
  bool global;
  bool constraints;  ///< takes inequality constraints (constraint_handling: optimizer)
  bool random;       ///< uses NLopt's random numbers (seeded with optimizer.seed)
  std::string_view description;
};
std::span<const TuningAlgorithm> tuning_algorithms();

struct Tuning {
  std::string source;  ///< the tuning file as given
  std::string text;
  /// The base scenario, its fixed overrides, the one controller, the sample draws (vary), the
  /// seed, samples = the tuning samples' count. Sample indices 0 .. samples-1 are the tuning
  /// samples, samples .. samples+held_out-1 the held-out ones: other draws of the same
  /// distributions.
  Study study;
  std::string controller;
  std::vector<TunedKey> keys;
  std::int64_t held_out = 0;
  std::vector<ObjectiveTerm> objective;
  std::vector<Constraint> constraints;
  enum class Handling { kPenalty, kOptimizer };
  Handling handling = Handling::kPenalty;
  double penalty = 100.0;           ///< score per unit of normalized violation (penalty mode)
  double failure_penalty = 1000.0;  ///< score per failed fraction of the samples
  const TuningAlgorithm* algorithm = nullptr;
  std::int64_t max_evaluations = 100;
  double max_time = 0.0;  ///< s; 0: no time budget
  std::uint64_t optimizer_seed = 1;
  double x_tolerance = 1e-4;  ///< in the normalized coordinates [0, 1]
  double initial_step = 0.1;  ///< local algorithms, normalized coordinates
  int population = 0;         ///< crs2, isres, esch; 0: NLopt's default

  std::size_t dimension() const;
  /// The values' columns: KEY, or KEY_x, KEY_y, KEY_z, KEY_psi for a per-DOF key.
  std::vector<std::string> value_columns() const;
  /// The start point (the file's `start` values or the base scenario's), one per column.
  std::vector<double> start() const;
  /// The overrides that apply `values` (one per column).
  std::vector<std::string> overrides(const std::vector<double>& values) const;
  /// The doubles each of overrides(values) sets (1, or 4 for a per-DOF key), for with_set().
  std::vector<std::vector<double>> numbers(const std::vector<double>& values) const;
  /// The study with `values` set after its `set` (with_set(): typed on the base read at load).
  Study study_with(const std::vector<double>& values) const;
  std::vector<std::int64_t> tuning_samples() const;
  std::vector<std::int64_t> held_out_samples() const;
};

/// Parses a tuning file; a relative `base:` is relative to `directory`. Throws TuningError.
Tuning parse_tuning(const std::string& text, const std::string& source_name,
                    const std::string& directory, const WorkLimits& limits = {});
/// Reads and parses the tuning file at `path`. Throws TuningError.
Tuning load_tuning(const std::string& path, const WorkLimits& limits = {});

// ---------------------------------------------------------------------------------------------
// Evaluations.

/// One sample's outcome at one point.
struct SampleOutcome {
  std::int64_t sample = 0;
  bool ok = false;                  ///< ran to the end, every named metric finite
  std::string reason;               ///< why not ok
  std::vector<double> terms;        ///< per objective term (NaN unless ok)
  std::vector<double> constraints;  ///< per constraint (NaN unless ok)
  /// ok and every constraint's value <= its max.
  bool success = false;
  Metrics metrics;  ///< the run's metrics, when it ran to the end
};

/// The median over the samples that are ok of every value of metric `metric` (per component,
/// NaN values left out; NaN when none is left).
std::vector<double> median_values(const MetricInfo& metric, const std::vector<SampleOutcome>& s);

/// One point evaluated on a set of samples.
struct Evaluation {
  std::int64_t index = 0;      ///< 1, 2, ... in the order run (the start is 1)
  std::vector<double> values;  ///< per value column
  std::vector<SampleOutcome> samples;
  std::int64_t failed = 0;          ///< samples not ok
  std::int64_t successes = 0;       ///< samples with success
  std::vector<double> terms;        ///< aggregate per objective term (over the ok samples)
  std::vector<double> constraints;  ///< aggregate per constraint
  std::vector<double> violations;   ///< per constraint
  double objective = 0.0;           ///< sum of weight x term; NaN if no sample ok
  double score = 0.0;               ///< what the optimizer minimizes
  bool feasible = false;            ///< every sample ok, every violation <= 0
  bool interrupted = false;         ///< stopped: not a result
  std::int64_t best_so_far = 0;     ///< the best evaluation's index after this one
  double seconds = 0.0;             ///< wall time (the one non-deterministic field)
};

/// Runs `values` on the samples `samples` of `tuning` on `threads` threads and aggregates. The
/// score is objective / |normalization| (+ penalty x the sum of positive violations in penalty
/// mode) + failure_penalty x the failed fraction (+ failure_penalty more when none is ok).
Evaluation evaluate(const Tuning& tuning, const std::vector<double>& values,
                    const std::vector<std::int64_t>& samples, int threads, double normalization,
                    StopRequest stop = nullptr);

/// The nominal run: the base scenario (no draws) with `values`, the tuned controller.
struct NominalRun {
  bool ok = false;
  std::string reason;
  Metrics metrics;
};
NominalRun run_nominal(const Tuning& tuning, const std::vector<double>& values);

/// The base scenario with `values` applied (what tuned.yaml is written from).
Scenario tuned_scenario(const Tuning& tuning, const std::vector<double>& values);

struct TuneOptions {
  int threads = 1;
  std::optional<std::int64_t> max_evaluations;  ///< overrides the file's
  StopRequest stop = nullptr;
  /// Called after every evaluation with it and the best so far (on the calling thread).
  std::function<void(const Evaluation&, const Evaluation& best)> on_evaluation;
};

struct TuneResult {
  std::vector<Evaluation> history;  ///< every evaluation, in order (history[0]: the start)
  std::size_t best = 0;             ///< index into history
  std::int64_t max_evaluations = 0;
  std::string stop_reason;  ///< "max_evaluations", "x_tolerance", "max_time", "interrupted", ...
  bool interrupted = false;
  double normalization = 1.0;  ///< |objective at the start| (1 if not usable)
  /// Start and best on the held-out samples (not run when interrupted).
  std::optional<Evaluation> held_out_start, held_out_best;
  NominalRun nominal_start, nominal_best;
};

/// Tunes. The best evaluation: the feasible one with the lowest objective (the earliest of
/// equals); when none is feasible, the one with the fewest failed samples, then the smallest
/// sum of positive violations, then the lowest score. Throws TuningError for an NLopt failure
/// before the first evaluation.
TuneResult tune(const Tuning& tuning, const TuneOptions& options);

// ---------------------------------------------------------------------------------------------
// Outputs.

/// history.csv: evaluation, the value columns, objective, score, feasible, failed, successes,
/// best (the index of the best evaluation so far),
/// the terms' and constraints' aggregates, and last `seconds` (wall time; the only column that
/// differs between runs).
std::string history_csv(const Tuning& tuning, const TuneResult& result);
std::string tune_summary_json(const Tuning& tuning, const TuneResult& result);
std::string tune_summary_md(const Tuning& tuning, const TuneResult& result);
/// tuned.yaml: the base scenario with the best values, every key explicit, and a header.
std::string tuned_yaml(const Tuning& tuning, const TuneResult& result);

/// Writes history.csv, summary.json, summary.md and tuned.yaml in `directory` atomically; when
/// `result.interrupted`, the .partial names (tuned.partial.yaml, ...) and the complete set is
/// removed (and the other way round). Throws OutputError.
void write_tune_outputs(const Tuning& tuning, const TuneResult& result,
                        const std::string& directory);

}  // namespace rovsmc
