// Robustness studies: Monte Carlo draws and grid sweeps of scenario keys, every sample run for
// every controller, aggregated into runs.csv and a summary (docs/studies.md).
//
// A study file names a base scenario, fixed overrides, the controllers, the number of samples,
// a seed, the keys that vary and how, and the spec a run must meet. Sample i's draws depend only
// on (seed, i, key index): a counter-based generator, so the result does not depend on thread
// count, process count, shard or order of execution.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/random.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {

namespace detail {
struct ResolvedScenario;  // scenario_files.hpp, internal
}  // namespace detail

/// A study file that cannot be read or is invalid; the message names file:line:col, the key
/// path and what is allowed.
class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How one varied key is drawn.
struct Distribution {
  enum class Kind {
    kUniform,       ///< uniform on [lo, hi]
    kNormal,        ///< normal(mean, std) restricted to [min, max] by rejection
    kChoice,        ///< one of `choices`, equally likely
    kScaleUniform,  ///< the base scenario's value times uniform on [lo, hi]
    kScaleNormal,   ///< the base scenario's value times normal(mean, std) in [min, max]
  };
  Kind kind = Kind::kUniform;
  double lo = 0.0, hi = 1.0;         ///< uniform, scale_uniform
  double mean = 0.0, std = 1.0;      ///< normal, scale_normal
  double min = -1e300, max = 1e300;  ///< normal bounds
  std::vector<std::string> choices;  ///< choice: YAML scalars, as written
  bool numeric() const { return kind != Kind::kChoice; }
};

/// Draw `stream` (0, 1, ... for the four DOF of a per-DOF key) of key `key` for sample `sample`.
/// Returns a number (kChoice: the index of the choice, as a double). Uses counter values
/// (seed, sample, key, 2^40 stream + j), j = 0, 1, ...; the normal uses Box-Muller on two of
/// them per attempt and rejects values outside [min, max] (parse_study requires [min, max] to
/// hold >= 1 % of the probability; after 2^20 attempts, a StudyError).
double draw(const Distribution& distribution, std::uint64_t seed, std::uint64_t sample,
            std::uint64_t key, std::uint64_t stream);

// ---------------------------------------------------------------------------------------------
// The study.

/// A scenario key drawn at random per sample.
struct VaryKey {
  std::string key;  ///< scenario key path, as for --set
  Distribution distribution;
  bool per_dof = false;  ///< four independent draws (a list) instead of one for all DOF
  /// For the scale distributions: the base scenario's value, 1 number or 4 (per DOF).
  std::vector<double> base;
};

/// A scenario key swept over a grid of values (YAML scalars as text).
struct SweepKey {
  std::string key;
  std::vector<std::string> values;
};

/// Success thresholds. A run succeeds when its status is ok and every threshold set holds on
/// every DOF: the maximum over the four DOF of the metric is at most the threshold.
struct StudySpec {
  std::optional<double> tracking_rms_max;    ///< max_dof tracking_rms [m, rad]
  std::optional<double> tracking_max_max;    ///< max_dof tracking_max [m, rad]
  std::optional<double> chattering_max;      ///< max_dof tau_total_variation [N/s, N m/s]
  std::optional<double> control_energy_max;  ///< control_energy [N^2 s]
};

/// A threshold of a spec, declared once: its key (in a study file's `spec` and summary.json's),
/// its text in summary.md, its member, and the metric it bounds (the maximum over the metric's
/// components; summary.json's `spec_metrics` names it for the figures).
struct SpecThreshold {
  const char* key;
  const char* text;
  std::optional<double> StudySpec::*threshold;
  const char* metric;
};
inline constexpr std::array<SpecThreshold, 4> kSpecThresholds{{
    {"tracking_rms_max", "max-DOF tracking RMS", &StudySpec::tracking_rms_max, "tracking_rms"},
    {"tracking_max_max", "max-DOF tracking max", &StudySpec::tracking_max_max, "tracking_max"},
    {"chattering_max", "max-DOF chattering (tau total variation)", &StudySpec::chattering_max,
     "tau_total_variation"},
    {"control_energy_max", "control energy", &StudySpec::control_energy_max, "control_energy"},
}};

/// A study's sample count, declared once: the file's `samples` (its default, range and
/// message) and `rovsmc study --samples` (its range, message and help) read it.
struct SampleCountRule {
  std::int64_t fallback;             ///< without a sweep: the total
  std::int64_t fallback_with_sweep;  ///< with a sweep: per grid point
  std::int64_t min, max;
  /// A whole number in [min, max] (a file's number, or --samples's).
  bool accepts(double n) const {
    return n >= static_cast<double>(min) && n <= static_cast<double>(max) && n == std::floor(n);
  }
  /// "an integer MIN..MAX", as the messages say it.
  std::string allowed() const {
    return "an integer " + std::to_string(min) + ".." + std::to_string(max);
  }
};
inline constexpr SampleCountRule kStudySamples{100, 1, 1, 10'000'000};

/// The thrusters of one layout a study's samples can have: the base scenario's (key empty), or
/// the one that value `value` of sweep or choice key `key` gives (a vehicle, a layout).
struct StudyLayout {
  std::string key;                     ///< empty: the base scenario (after `set`)
  std::string value;                   ///< the sweep value or choice, as runs.csv writes it
  std::vector<std::string> thrusters;  ///< the names of u1..uN, in order
};

/// The host's laws of the controllers with law.type external (Python's controller=factory): a
/// new law for one run of controller `controller` with its parameters (controllers.NAME.
/// parameters). Called on the study's worker threads at the start of each run; may throw (the
/// run then fails with the message).
using ExternalLawFactory = std::function<std::unique_ptr<ExternalLaw>(
    const std::string& controller, const std::vector<PluginParameter>& parameters)>;

/// simulate() of `controller` of `scenario` (without logging but into `sink`, which may be
/// null); a law.type external one with the law `laws` makes (std::invalid_argument when `laws`
/// is null or empty).
SimulationResult simulate_controller(const Scenario& scenario, const NamedController& controller,
                                     const ExternalLawFactory* laws, LogSink* sink);

struct Study {
  std::string source;     ///< the study file's name as given (prefixes messages)
  std::string text;       ///< the study file's text
  std::string base_file;  ///< the base scenario file, resolved; empty: the built-in paper one
  std::string base_text;  ///< its text (empty for the built-in one)
  std::vector<std::string> set;          ///< fixed overrides, KEY=VALUE
  std::vector<std::string> controllers;  ///< to run, in order
  std::int64_t samples =
      kStudySamples.fallback;  ///< without sweep: the total; with sweep: per grid point
  std::uint64_t seed = 1;
  std::vector<VaryKey> vary;
  std::vector<SweepKey> sweep;  ///< 0, 1 or 2 keys; grid in row-major order (last key fastest)
  StudySpec spec;
  int keep_worst = 0;
  /// The base scenario with `set` applied (validated when the study was parsed).
  Scenario base;
  /// The same, read once with what the reader's messages need: each sample is a copy of it
  /// with its numeric draws set typed (internal; null, or read with other overrides than
  /// `set`: every sample goes through text; see with_set()).
  std::shared_ptr<const detail::ResolvedScenario> resolved;
  /// What the command line allows (its plugins, WorkLimits::allowed_plugins), for every read
  /// of the base scenario.
  WorkLimits limits;
  /// The base's layout first; then, for each sweep key and `vary` choice (not per DOF) of which
  /// a value gives other thrusters than the base (`vehicle`, `thrusters.layout`), every value
  /// of that key with its thrusters, in value_columns() order. Found at load time: runs.csv's
  /// header is known before any run, the same for every shard, MPI rank and merge.
  std::vector<StudyLayout> layouts;
  /// The laws of its law.type external controllers (null: none; limits.external_laws is set
  /// where they are): shared by the copies of the study (with_set).
  std::shared_ptr<const ExternalLawFactory> external_laws;

  /// runs.csv's columns per per-thruster metric: the most thrusters of any layout (1 to
  /// kMaxThrusters); the base's when `layouts` is empty.
  int thruster_columns() const;

  std::int64_t grid_size() const;      ///< product of the sweep keys' value counts, 1 if none
  std::int64_t total_samples() const;  ///< samples * grid_size()
  /// The columns of the drawn values in runs.csv: a sweep key's name; a vary key's name, or
  /// KEY_x, KEY_y, KEY_z, KEY_psi for a per-DOF draw.
  std::vector<std::string> value_columns() const;
};

/// Parses a study; a relative `base:` is relative to `directory`. Throws StudyError.
Study parse_study(const std::string& text, const std::string& source_name,
                  const std::string& directory, const WorkLimits& limits = {});
/// Reads and parses the study file at `path`. Throws StudyError.
Study load_study(const std::string& path, const WorkLimits& limits = {});

/// One drawn value of a sample (a value column's field): the number the sample ran with, where
/// it ran with one (a draw, a scale factor, a sweep value or choice that is one plain number,
/// the double its text reads as), and its text as runs.csv writes it (a draw: the shortest text
/// that reads back as the number; a sweep value or choice: the YAML scalar as written). A name,
/// a path or a list has text only.
struct StudyValue {
  std::optional<double> number;
  std::string text;
  bool operator==(const StudyValue&) const = default;
};
/// A sweep value's, choice's or runs.csv field's text as a StudyValue: with the number when the
/// text is one plain number (digits, sign, point, exponent), as a sample runs with it.
StudyValue study_value(std::string text);

/// One sample's values, and the overrides that apply them.
struct Sample {
  std::int64_t index = 0;
  std::vector<StudyValue> values;      ///< per value_columns()
  std::vector<std::string> overrides;  ///< KEY=VALUE, applied after the study's `set`
  /// Per override, the doubles it sets (1, or 4 for a per-DOF key; empty: a name, as text).
  std::vector<std::vector<double>> numbers;
};
Sample draw_sample(const Study& study, std::int64_t index);

/// The outcome of one (sample, controller) run: a row of runs.csv, typed.
struct StudyRun {
  enum class Status {
    kOk,
    kDiverged,
    kFailed,
    kInterrupted,  ///< stopped (or not started) because the study was interrupted
  };
  std::int64_t sample = 0;
  std::vector<StudyValue> values;  ///< the sample's drawn values, per value_columns()
  std::string controller;
  Status status = Status::kOk;
  std::string reason;  ///< why diverged, failed or interrupted
  Metrics metrics;     ///< valid when kOk
};
/// "ok", "diverged", "failed", "interrupted".
const char* status_name(StudyRun::Status status);
/// The status called `name`, if any.
std::optional<StudyRun::Status> parse_status(const std::string& name);

/// Asked while a run is simulated (every kStopPollSteps steps) whether to stop it: true stops
/// it, and the run and the sample's remaining ones are kInterrupted. Cheap and thread-safe,
/// e.g. a relaxed load of a flag set by a signal handler.
using StopRequest = bool (*)();

/// `study` with `overrides` (KEY=VALUE) appended to its `set` (the tuner's values), `numbers[k]`
/// the doubles of overrides[k] (empty: a name). Its samples start from the base read at load with
/// them set typed; when a key takes its value only as text, or a value is refused, they are read
/// as text, and a refused value fails each sample with the reader's message. `base` is kept.
Study with_set(const Study& study, const std::vector<std::string>& overrides,
               const std::vector<std::vector<double>>& numbers);

/// Resolves sample `sample`'s scenario (throws ScenarioError if the drawn values are invalid).
Scenario sample_scenario(const Study& study, const Sample& sample);

/// Runs sample `index` for every controller of the study, without logging. Never throws for an
/// invalid draw or a diverging run: those become kFailed and kDiverged (as does a sample with
/// more thrusters than thruster_columns(), which runs.csv could not hold). `stop` (may be null) is
/// polled during each run; once it returns true, the run and the ones after it are kInterrupted.
std::vector<StudyRun> run_sample(const Study& study, std::int64_t index,
                                 StopRequest stop = nullptr);

/// Runs the samples `samples` (indices) on `threads` worker threads (clamped to 1 ... the number
/// of samples), each with run_sample(study, index, stop); adds each sample's run count to
/// `runs_done` (may be null) as it finishes, for a progress display. Once `stop` returns true no
/// sample is started any more and the runs in flight stop (kInterrupted). Returns the runs of
/// every sample started, in the order of `samples`: the same whatever the thread count.
std::vector<StudyRun> run_samples(const Study& study, const std::vector<std::int64_t>& samples,
                                  int threads, StopRequest stop = nullptr,
                                  std::atomic<long long>* runs_done = nullptr);

// ---------------------------------------------------------------------------------------------
// runs.csv and the summary.

/// Metrics shaped like runs.csv's columns: thruster_count = study.thruster_columns().
Metrics metrics_shape(const Study& study);
/// The columns of runs.csv: sample, the value columns, controller, status, reason, then
/// metric_columns(metrics_shape(study)) (tracking_rms_x ... final_gamma2_psi; the per-thruster
/// metrics with u1..u<thruster_columns()>).
std::vector<std::string> runs_csv_columns(const Study& study);
/// The header line of runs.csv (with newline).
std::string runs_csv_header(const Study& study);
/// A run's metric fields, in the order of runs.csv's metric columns: its values, or nullopt
/// (an empty field) when the run is not ok or the thruster is past its vehicle's last.
std::vector<std::optional<double>> metric_fields(const Study& study, const StudyRun& run);
/// One row (with newline), exactly runs_csv_columns(study) fields: metric_fields(), empty ones
/// empty. The reason and the values have commas, quotes and newlines replaced so a row never
/// needs CSV quoting.
std::string runs_csv_row(const Study& study, const StudyRun& run);
/// The whole file: the header and a row per run.
std::string runs_csv(const Study& study, const std::vector<StudyRun>& runs);
/// Reads a runs.csv of `study` (as written by runs_csv, e.g. by a shard on another machine)
/// back into typed runs. Columns are found by name: every column of runs_csv_columns(study)
/// must be there once, and no other. Checks every field (sample index in range, a controller of
/// the study, a known status, metrics numbers when ok and empty otherwise; an ok run's thruster
/// count is the numbers of its first per-thruster metric, every per-thruster metric then has
/// that many and is empty after). Throws StudyError naming `source`, the line and the column.
std::vector<StudyRun> read_runs_csv(const Study& study, const std::string& text,
                                    const std::string& source);
/// Runs as a binary record (MPI ranks send theirs to rank 0): every field of every run, each
/// double bit for bit (NaN payloads, infinities, -0) and every string byte for byte, integers
/// and doubles little-endian. Not a file format: written and read by the same build.
std::string encode_runs(const std::vector<StudyRun>& runs);
/// The runs of encode_runs(). Checks the record against `study` (value count, controller,
/// status, thruster count, no bytes missing or left over); throws StudyError naming `source`.
std::vector<StudyRun> decode_runs(const Study& study, std::string_view bytes,
                                  const std::string& source);
/// Sorts runs by sample, then by the study's controller order (stable, deterministic).
void sort_runs(const Study& study, std::vector<StudyRun>& runs);

/// thrusters.json: the study's thruster_columns(), the base's thruster names and each entry of
/// layouts after it as {key, value, thrusters} (docs/studies.md).
std::string thrusters_json(const Study& study);

/// summary.json and summary.md of `runs` (sorted). `partial` marks an interrupted study; its
/// kInterrupted runs are not counted as done.
std::string summary_json(const Study& study, const std::vector<StudyRun>& runs, bool partial);
std::string summary_md(const Study& study, const std::vector<StudyRun>& runs, bool partial);

/// The runs to keep time series of: the study's keep_worst ok runs with the largest max-DOF
/// tracking RMS (ties: lower sample first, then controller order).
std::vector<const StudyRun*> worst_runs(const Study& study, const std::vector<StudyRun>& runs);

/// Re-runs (sample, controller) with a CSV log to `csv_path` (a diverged run leaves
/// .partial.csv). `stop` as for run_sample; returns false if it stopped the run (then
/// .partial.csv too). Throws ScenarioError, OutputError.
bool rerun_with_log(const Study& study, std::int64_t sample, const std::string& controller,
                    const std::string& csv_path, StopRequest stop = nullptr);

/// Writes the study's outputs in `directory`, each atomically: runs.csv, summary.json and
/// summary.md; or, when `partial`, runs.partial.csv, summary.partial.json and summary.partial.md;
/// and thrusters.json either way.
/// Either way the other set is removed, so the directory never mixes a complete and a partial
/// study. `runs` sorted. Throws OutputError.
void write_study_outputs(const Study& study, const std::vector<StudyRun>& runs,
                         const std::string& directory, bool partial);

/// Percentile p in [0, 100] of sorted values, linear interpolation between order statistics
/// (numpy's default); NaN when empty.
double percentile(const std::vector<double>& sorted, double p);

/// A shard manifest (shard.yaml): the study text and source, so `study merge` can rebuild the
/// study, and which shard it is. Parsing checks it; throws StudyError.
std::string shard_manifest(const Study& study, const std::string& directory, int shard, int shards);
struct ShardInfo {
  std::string source, directory, text;
  std::int64_t samples = 0;  ///< Study::samples as run (after any --samples)
  int shard = 1, shards = 1;
};
ShardInfo parse_shard_manifest(const std::string& text, const std::string& source);

/// Does sample i belong to shard `shard` (1-based) of `shards`: i mod shards == shard - 1.
inline bool in_shard(std::int64_t sample, int shard, int shards) {
  return sample % shards == shard - 1;
}

}  // namespace rovsmc
