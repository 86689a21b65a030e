#include "study_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>

#ifdef ROVSMC_HAVE_MPI
#include <mpi.h>
#endif

#include "commands.hpp"
#include "interrupt.hpp"
#include "launcher.hpp"
#include "messages.hpp"
#include "progress.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/study.hpp"

namespace rovsmc::cli {

namespace {

namespace fs = std::filesystem;

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

bool make_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) error("cannot create output directory '" + dir.string() + "': " + ec.message());
  return !ec;
}

// Draws DIR/figures/*.png. Not fatal: a study's numbers stand without its figures. A failure
// is reported with the script's own message (a missing module, a bad file, a column mismatch:
// python/rovsmc_study_plot.py), not a guess at its cause.
void plot(const std::string& dir, bool quiet) {
  std::vector<std::string> args{dir};
  if (quiet) args.emplace_back("--quiet");
  if (const std::optional<std::string> what = run_figures_script(study_plot_script(), args)) {
    warning("figures skipped: " + *what + "; runs.csv and the summaries are complete");
  }
}

struct Counts {
  long long ok = 0, diverged = 0, failed = 0, interrupted = 0;
};
Counts count(const std::vector<StudyRun>& runs) {
  Counts c;
  for (const StudyRun& r : runs) {
    switch (r.status) {
      case StudyRun::Status::kOk:
        ++c.ok;
        break;
      case StudyRun::Status::kDiverged:
        ++c.diverged;
        break;
      case StudyRun::Status::kFailed:
        ++c.failed;
        break;
      case StudyRun::Status::kInterrupted:
        ++c.interrupted;
        break;
    }
  }
  return c;
}

// The worst runs' time series, DIR/worst/sampleI_CONTROLLER.csv. False if interrupted (the
// run then left a .partial.csv).
bool write_worst(const Study& study, const std::vector<StudyRun>& runs, const fs::path& worst) {
  for (const StudyRun* r : worst_runs(study, runs)) {
    const std::string csv =
        (worst / ("sample" + std::to_string(r->sample) + "_" + r->controller + ".csv")).string();
    if (!rerun_with_log(study, r->sample, r->controller, csv, &interrupted)) return false;
  }
  return true;
}

// The outputs of a complete (or interrupted) study from its sorted runs.
int finish(const Study& study, const std::vector<StudyRun>& runs, const std::string& dir,
           bool partial, bool quiet, bool no_plots) {
  try {
    write_study_outputs(study, runs, dir, partial);
    if (!partial && study.keep_worst > 0) {
      const fs::path worst = fs::path(dir) / "worst";
      if (!make_directory(worst)) return kExitOutputError;
      if (!write_worst(study, runs, worst)) {
        error("interrupted while writing the worst runs' time series in " + worst.string() +
              " (runs.csv and the summaries are complete)");
        return interrupted_exit_status();
      }
    }
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitOutputError;
  }
  const Counts c = count(runs);
  const long long total = study.total_samples() * static_cast<long long>(study.controllers.size());
  if (partial) {
    const long long done = static_cast<long long>(runs.size()) - c.interrupted;
    error("interrupted: " + std::to_string(done) + " of " + std::to_string(total) + " runs done, " +
          std::to_string(c.interrupted) +
          " of the samples in flight stopped (status interrupted); wrote " +
          (fs::path(dir) / "runs.partial.csv").string() + " and " +
          (fs::path(dir) / "summary.partial.md").string() + " (marked partial)");
    return interrupted_exit_status();
  }
  if (!no_plots) plot(dir, quiet);
  if (!quiet) {
    std::printf(
        "%lld runs: %lld ok, %lld diverged, %lld failed; wrote %s/runs.csv, summary.json, "
        "summary.md\n",
        static_cast<long long>(runs.size()), c.ok, c.diverged, c.failed, dir.c_str());
  }
  return kExitOk;
}

bool parse_shard(const std::string& text, int& shard, int& shards) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    shard = std::stoi(text.substr(0, slash), &a);
    shards = std::stoi(text.substr(slash + 1), &b);
    return a == slash && b == text.size() - slash - 1 && shards >= 1 && shard >= 1 &&
           shard <= shards;
  } catch (const std::exception&) {
    return false;
  }
}

// Launched by mpirun (Open MPI, or a PMI launcher)? Only then is MPI initialised, so a plain
// `rovsmc study` never starts MPI's runtime.
bool under_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

// The study with the command line's --samples, --shard and --threads checked.
struct Invocation {
  Study study;
  int shard = 1, shards = 1;
};
Invocation load(const StudyOptions& options) {
  Invocation run;
  WorkLimits limits;
  limits.allowed_plugins = options.allowed_plugins;
  run.study = load_study(options.file, limits);
  if (options.samples != StudyOptions::kSamplesOfTheFile) {
    if (!kStudySamples.accepts(static_cast<double>(options.samples))) {
      throw StudyError("--samples " + std::to_string(options.samples) +
                       ": out of range; allowed: " + kStudySamples.allowed());
    }
    run.study.samples = options.samples;
  }
  if (!options.shard.empty() && !parse_shard(options.shard, run.shard, run.shards)) {
    throw StudyError("--shard " + options.shard + ": allowed: I/N with 1 <= I <= N");
  }
  if (options.threads < 0) {
    throw StudyError("--threads " + std::to_string(options.threads) +
                     ": out of range; allowed: 0 (every core) or N >= 1");
  }
  return run;
}

// Worker threads that help: at most one per hardware thread and one per sample to run (a
// sample's controllers run in turn). Says so when --threads asked for more.
int worker_threads(const StudyOptions& options, std::size_t samples) {
  const long long hardware = std::max(1u, std::thread::hardware_concurrency());
  const long long useful = std::min<long long>(hardware, std::max<long long>(1, samples));
  if (options.threads == 0) return static_cast<int>(useful);
  if (options.threads > useful && !options.quiet) {
    note("--threads " + std::to_string(options.threads) + " clamped to " + std::to_string(useful) +
         " (" + std::to_string(hardware) + " hardware threads, " + std::to_string(samples) +
         " samples to run)");
  }
  return static_cast<int>(std::min<long long>(options.threads, useful));
}

// Runs the samples `owned` on `threads` threads (run_samples), with the progress bar when
// `progress`. On SIGINT or SIGTERM no sample is started any more and the runs in flight stop
// (kInterrupted). Returns the runs of every sample started, in the order of `owned`.
std::vector<StudyRun> run_with_progress(const Study& study, const std::vector<std::int64_t>& owned,
                                        int threads, bool progress) {
  const auto controllers = static_cast<long long>(study.controllers.size());
  std::atomic<long long> runs_done{0};
  const long long my_total = static_cast<long long>(owned.size()) * controllers;
  Progress bar("", static_cast<double>(my_total), "runs", progress, true);
  std::vector<StudyRun> runs;
  {
    std::jthread work([&] { runs = run_samples(study, owned, threads, &interrupted, &runs_done); });
    while (bar.shown() && runs_done.load() < my_total && !interrupted()) {
      bar.update(static_cast<double>(runs_done.load()), true);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  bar.update(static_cast<double>(runs_done.load()), true);
  bar.finish();
  return runs;
}

#ifdef ROVSMC_HAVE_MPI
// Rank 0 gathers every rank's runs (as binary records, encode_runs: the runs as computed, every
// double bit for bit) and whether any rank was interrupted. Returns false on the other ranks,
// which are then done.
bool gather_runs(const Study& study, int rank, int ranks, std::vector<StudyRun>& runs,
                 bool& stopped) {
  int local_interrupted = stopped ? 1 : 0, any_interrupted = 0;
  MPI_Allreduce(&local_interrupted, &any_interrupted, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  stopped = any_interrupted != 0;
  const std::string record = encode_runs(runs);
  // MPI_Gatherv counts in int: every rank learns the total, so all give up together.
  long long local_bytes = static_cast<long long>(record.size()), all_bytes = 0;
  MPI_Allreduce(&local_bytes, &all_bytes, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  if (all_bytes > std::numeric_limits<int>::max()) {
    throw StudyError("MPI: the ranks' runs are " + std::to_string(all_bytes) +
                     " bytes, more than MPI_Gatherv's 2^31 - 1 (use more shards)");
  }
  const int size = static_cast<int>(record.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks));
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(ranks), 0);
  std::string all;
  if (rank == 0) {
    long long sum = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[r] = static_cast<int>(sum);
      sum += sizes[r];
    }
    all.resize(static_cast<std::size_t>(sum));
  }
  MPI_Gatherv(record.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  if (rank != 0) return false;
  runs.clear();
  for (int r = 0; r < ranks; ++r) {
    const std::string_view bytes = std::string_view(all).substr(
        static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r]));
    for (StudyRun& run :
         decode_runs(study, bytes, "(runs of MPI rank " + std::to_string(r) + ")")) {
      runs.push_back(std::move(run));
    }
  }
  return true;
}
#endif

// A shard writes its runs and a manifest for `rovsmc study merge`.
int write_shard(const StudyOptions& options, const Invocation& invocation,
                const std::vector<StudyRun>& runs, bool stopped) {
  try {
    const std::string csv = runs_csv(invocation.study, runs);
    const fs::path dir(options.out_dir);
    if (stopped) {
      write_file_atomically((dir / "runs.partial.csv").string(), csv);
      error("interrupted: shard " + options.shard + " incomplete; wrote " +
            (dir / "runs.partial.csv").string() + " (merge needs complete shards)");
      return interrupted_exit_status();
    }
    fs::path parent = fs::path(options.file).parent_path();
    if (parent.empty()) parent = ".";
    std::error_code ec;
    const std::string directory = fs::absolute(parent, ec).lexically_normal().string();
    write_file_atomically((dir / "runs.csv").string(), csv);
    write_file_atomically(
        (dir / "shard.yaml").string(),
        shard_manifest(invocation.study, directory, invocation.shard, invocation.shards));
    if (!options.quiet) {
      std::printf("shard %d/%d: %zu runs; wrote %s/runs.csv and shard.yaml\n", invocation.shard,
                  invocation.shards, runs.size(), options.out_dir.c_str());
    }
    return kExitOk;
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  }
}

}  // namespace

int study_command(const StudyOptions& options) {
  Invocation invocation;
  try {
    invocation = load(options);
  } catch (const StudyError& e) {
    error(e.what());
    return kExitBadInput;
  }
  const Study& study = invocation.study;

  int rank = 0, ranks = 1;
  bool mpi = false;
#ifdef ROVSMC_HAVE_MPI
  if (under_mpi_launcher()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    mpi = true;
  }
#endif
  struct MpiFinalize {
    bool on;
    ~MpiFinalize() {
#ifdef ROVSMC_HAVE_MPI
      if (on) MPI_Finalize();
#endif
    }
  } finalize{mpi};

  // This process's samples: the shard's (i mod N = I - 1), then every ranks-th of those.
  std::vector<std::int64_t> owned;
  {
    std::int64_t position = 0;
    for (std::int64_t i = 0; i < study.total_samples(); ++i) {
      if (!in_shard(i, invocation.shard, invocation.shards)) continue;
      if (position++ % ranks == rank) owned.push_back(i);
    }
  }
  if (rank == 0 && !make_directory(options.out_dir)) return kExitOutputError;

  // SIGINT, SIGTERM: the first stops the runs (those in flight within milliseconds, marked
  // interrupted); the second kills.
  install_interrupt_handlers();
  const bool progress = !options.quiet && rank == 0 && stderr_is_terminal();
  std::vector<StudyRun> runs =
      run_with_progress(study, owned, worker_threads(options, owned.size()), progress);
  bool stopped = interrupted();

#ifdef ROVSMC_HAVE_MPI
  if (mpi) {
    try {
      if (!gather_runs(study, rank, ranks, runs, stopped)) {
        return stopped ? interrupted_exit_status() : kExitOk;
      }
    } catch (const StudyError& e) {
      error(std::string("internal: ") + e.what());
      return kExitOutputError;
    }
  }
#endif
  sort_runs(study, runs);

  if (!options.shard.empty()) return write_shard(options, invocation, runs, stopped);
  return finish(study, runs, options.out_dir, stopped, options.quiet, options.no_plots);
}
namespace {

// The shards given to `study merge`: the study (rebuilt from the first manifest) and every run.
struct Merge {
  WorkLimits limits;  // the command line's (its allowed plugins)
  Study study;
  std::optional<ShardInfo> first;
  std::set<int> seen;
  std::vector<StudyRun> runs;
};

// Reads shard directory `dir` into `merge`, checking it is a complete shard of the same study.
void read_shard(const std::string& dir, Merge& merge) {
  const std::string manifest_path = (fs::path(dir) / "shard.yaml").string();
  std::string text;
  if (!read_file(manifest_path, text)) {
    throw StudyError("cannot read " + manifest_path +
                     " (is it a complete shard of `rovsmc study --shard I/N`?)");
  }
  const ShardInfo info = parse_shard_manifest(text, manifest_path);
  if (!merge.first) {
    merge.first = info;
    merge.study = parse_study(info.text, info.source, info.directory, merge.limits);
    merge.study.samples = info.samples;
  } else if (info.text != merge.first->text || info.source != merge.first->source ||
             info.shards != merge.first->shards || info.samples != merge.first->samples) {
    throw StudyError(manifest_path + ": a shard of another study (or of another --samples)");
  }
  if (!merge.seen.insert(info.shard).second) {
    throw StudyError(manifest_path + ": shard " + std::to_string(info.shard) + " given twice");
  }
  const std::string csv_path = (fs::path(dir) / "runs.csv").string();
  if (!read_file(csv_path, text)) throw StudyError("cannot read " + csv_path);
  for (StudyRun& r : read_runs_csv(merge.study, text, csv_path)) {
    if (!in_shard(r.sample, info.shard, info.shards)) {
      throw StudyError(csv_path + ": sample " + std::to_string(r.sample) +
                       " does not belong to shard " + std::to_string(info.shard) + "/" +
                       std::to_string(info.shards));
    }
    if (r.status == StudyRun::Status::kInterrupted) {
      throw StudyError(csv_path + ": sample " + std::to_string(r.sample) + ", " + r.controller +
                       ": an interrupted run; run shard " + std::to_string(info.shard) + "/" +
                       std::to_string(info.shards) + " again");
    }
    merge.runs.push_back(std::move(r));
  }
}

// Every shard there, every run once.
void check_complete(Merge& merge) {
  const int shards = merge.first->shards;
  if (static_cast<int>(merge.seen.size()) != shards) {
    std::string missing;
    for (int s = 1; s <= shards; ++s) {
      if (!merge.seen.count(s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
    }
    throw StudyError("study merge: missing shard(s) " + missing + " of " + std::to_string(shards));
  }
  sort_runs(merge.study, merge.runs);
  const auto same = [](const StudyRun& a, const StudyRun& b) {
    return a.sample == b.sample && a.controller == b.controller;
  };
  const auto twice = std::adjacent_find(merge.runs.begin(), merge.runs.end(), same);
  if (twice != merge.runs.end()) {
    throw StudyError("study merge: sample " + std::to_string(twice->sample) + ", " +
                     twice->controller + " appears twice");
  }
  const auto expected =
      static_cast<std::size_t>(merge.study.total_samples()) * merge.study.controllers.size();
  if (merge.runs.size() != expected) {
    throw StudyError("study merge: " + std::to_string(merge.runs.size()) + " runs; expected " +
                     std::to_string(expected));
  }
}

}  // namespace

int study_merge_command(const StudyMergeOptions& options) {
  // The output directory: --out DIR, or the first positional (the original form).
  std::string out_dir = options.out_dir;
  std::vector<std::string> shard_dirs = options.shard_dirs;
  if (out_dir.empty() && !shard_dirs.empty()) {
    out_dir = shard_dirs.front();
    shard_dirs.erase(shard_dirs.begin());
  }
  Merge merge;
  merge.limits.allowed_plugins = options.allowed_plugins;
  try {
    if (out_dir.empty()) {
      throw StudyError("study merge: no output directory; give --out DIR (or DIR_OUT first)");
    }
    if (shard_dirs.empty()) throw StudyError("study merge: no shard directories given");
    for (const std::string& dir : shard_dirs) read_shard(dir, merge);
    check_complete(merge);
  } catch (const StudyError& e) {
    error(e.what());
    return kExitBadInput;
  }
  if (!make_directory(out_dir)) return kExitOutputError;
  return finish(merge.study, merge.runs, out_dir, false, options.quiet, options.no_plots);
}

}  // namespace rovsmc::cli
