#include "study_command.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#ifdef ROVSMC_HAVE_MPI
#include <mpi.h>
#endif

#include "commands.hpp"
#include "interrupt.hpp"
#include "launcher.hpp"
#include "progress.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/study.hpp"

namespace rovsmc::cli {

namespace {

namespace fs = std::filesystem;

void error(const std::string& message) {
  std::cerr << "rovsmc: error: " << message << '\n';
}
void warning(const std::string& message) {
  std::cerr << "rovsmc: warning: " << message << '\n';
}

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

// Draws DIR/figures/*.png. Not fatal: a study's numbers stand without its figures.
void plot(const std::string& dir, bool quiet) {
  std::vector<std::string> args{dir};
  if (quiet) args.emplace_back("--quiet");
  std::string why;
  if (run_python(study_plot_script(), args, why) != 0) {
    warning("figures skipped: " + (why.empty() ? std::string("rovsmc_study_plot.py failed") : why) +
            " (it needs numpy and matplotlib: scripts/install-deps); runs.csv and the "
            "summaries are complete");
  }
}

struct Counts {
  long long ok = 0, diverged = 0, failed = 0;
};
Counts count(const std::vector<RunRow>& rows) {
  Counts c;
  for (const RunRow& r : rows) {
    if (r.status == "ok") {
      ++c.ok;
    } else if (r.status == "diverged") {
      ++c.diverged;
    } else {
      ++c.failed;
    }
  }
  return c;
}

// The outputs of a complete (or interrupted) study from its sorted rows.
int finish(const Study& study, const std::vector<RunRow>& rows, const std::string& dir,
           bool partial, bool quiet, bool no_plots) {
  try {
    write_study_outputs(study, rows, dir, partial);
    if (!partial && study.keep_worst > 0) {
      const fs::path worst = fs::path(dir) / "worst";
      if (!make_directory(worst)) return kExitOutputError;
      for (const RunRow* r : worst_runs(study, rows)) {
        rerun_with_log(
            study, r->sample, r->controller,
            (worst / ("sample" + std::to_string(r->sample) + "_" + r->controller + ".csv"))
                .string());
      }
    }
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitOutputError;
  }
  const Counts c = count(rows);
  const long long total = study.total_samples() * static_cast<long long>(study.controllers.size());
  if (partial) {
    error("interrupted: " + std::to_string(rows.size()) + " of " + std::to_string(total) +
          " runs done; wrote " + (fs::path(dir) / "runs.partial.csv").string() + " and " +
          (fs::path(dir) / "summary.partial.md").string() + " (marked partial)");
    return interrupted_exit_status();
  }
  if (!no_plots) plot(dir, quiet);
  if (!quiet) {
    std::printf(
        "%lld runs: %lld ok, %lld diverged, %lld failed; wrote %s/runs.csv, summary.json, "
        "summary.md\n",
        static_cast<long long>(rows.size()), c.ok, c.diverged, c.failed, dir.c_str());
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

}  // namespace

int study_command(const StudyOptions& options) {
  Study study;
  int shard = 1, shards = 1;
  try {
    study = load_study(options.file);
    if (options.samples < 0) {
      throw StudyError("--samples " + std::to_string(options.samples) +
                       ": out of range; allowed: N >= 1");
    }
    if (options.samples > 0) study.samples = options.samples;
    if (!options.shard.empty() && !parse_shard(options.shard, shard, shards)) {
      throw StudyError("--shard " + options.shard + ": allowed: I/N with 1 <= I <= N");
    }
    if (options.threads < 0) {
      throw StudyError("--threads " + std::to_string(options.threads) +
                       ": out of range; allowed: 0 (every core) or N >= 1");
    }
  } catch (const StudyError& e) {
    error(e.what());
    return kExitBadInput;
  }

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
      if (!in_shard(i, shard, shards)) continue;
      if (position++ % ranks == rank) owned.push_back(i);
    }
  }
  if (rank == 0 && !make_directory(options.out_dir)) return kExitOutputError;

  // SIGINT, SIGTERM: the first stops launching runs (those running finish); the second kills.
  install_interrupt_handlers();
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = static_cast<int>(std::min<std::int64_t>(
      options.threads > 0 ? options.threads : hardware, std::max<std::int64_t>(1, owned.size())));
  const auto controllers = static_cast<long long>(study.controllers.size());
  std::vector<std::string> lines(owned.size());
  std::vector<char> done(owned.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<long long> runs_done{0};
  const auto worker = [&] {
    while (!interrupted()) {
      const std::size_t j = next.fetch_add(1);
      if (j >= owned.size()) return;
      const Sample sample = draw_sample(study, owned[j]);
      std::string text;
      for (const StudyRun& run : run_sample(study, owned[j]))
        text += runs_csv_row(study, sample, run);
      lines[j] = std::move(text);
      done[j] = 1;
      runs_done.fetch_add(controllers);
    }
  };
  const long long my_total = static_cast<long long>(owned.size()) * controllers;
  Progress progress("", static_cast<double>(my_total), "runs",
                    !options.quiet && rank == 0 && stderr_is_terminal(), true);
  {
    std::vector<std::jthread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    while (progress.shown() && runs_done.load() < my_total && !interrupted()) {
      progress.update(static_cast<double>(runs_done.load()), true);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  progress.update(static_cast<double>(runs_done.load()), true);
  progress.finish();
  bool stopped = interrupted();
  std::string body;
  for (std::size_t j = 0; j < owned.size(); ++j) {
    if (done[j]) body += lines[j];
  }

#ifdef ROVSMC_HAVE_MPI
  if (mpi) {
    // Rank 0 gathers every rank's rows (text) and whether any was interrupted.
    int local_interrupted = stopped ? 1 : 0, any_interrupted = 0;
    MPI_Allreduce(&local_interrupted, &any_interrupted, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    stopped = any_interrupted != 0;
    const int size = static_cast<int>(body.size());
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
    MPI_Gatherv(body.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    if (rank != 0) return stopped ? interrupted_exit_status() : kExitOk;
    body = std::move(all);
  }
#endif

  std::vector<RunRow> rows;
  try {
    rows = parse_runs_csv(study, runs_csv_header(study) + body, "(rows)");
  } catch (const StudyError& e) {
    error(std::string("internal: ") + e.what());
    return kExitOutputError;
  }
  sort_rows(study, rows);

  if (!options.shard.empty()) {
    // A shard writes its rows and a manifest for `rovsmc study merge`.
    try {
      std::string csv = runs_csv_header(study);
      for (const RunRow& r : rows) csv += r.line;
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
      write_file_atomically((dir / "shard.yaml").string(),
                            shard_manifest(study, directory, shard, shards));
      if (!options.quiet) {
        std::printf("shard %d/%d: %zu runs; wrote %s/runs.csv and shard.yaml\n", shard, shards,
                    rows.size(), options.out_dir.c_str());
      }
      return kExitOk;
    } catch (const OutputError& e) {
      error(e.what());
      return kExitOutputError;
    }
  }
  return finish(study, rows, options.out_dir, stopped, options.quiet, options.no_plots);
}

int study_merge_command(const StudyMergeOptions& options) {
  Study study;
  std::vector<RunRow> rows;
  try {
    if (options.shard_dirs.empty()) throw StudyError("study merge: no shard directories given");
    std::optional<ShardInfo> first;
    std::set<int> seen;
    for (const std::string& dir : options.shard_dirs) {
      const std::string manifest_path = (fs::path(dir) / "shard.yaml").string();
      std::string text;
      if (!read_file(manifest_path, text)) {
        throw StudyError("cannot read " + manifest_path +
                         " (is it a complete shard of `rovsmc study --shard I/N`?)");
      }
      const ShardInfo info = parse_shard_manifest(text, manifest_path);
      if (!first) {
        first = info;
        study = parse_study(info.text, info.source, info.directory);
        study.samples = info.samples;
      } else if (info.text != first->text || info.source != first->source ||
                 info.shards != first->shards || info.samples != first->samples) {
        throw StudyError(manifest_path + ": a shard of another study (or of another --samples)");
      }
      if (!seen.insert(info.shard).second) {
        throw StudyError(manifest_path + ": shard " + std::to_string(info.shard) + " given twice");
      }
      const std::string csv_path = (fs::path(dir) / "runs.csv").string();
      if (!read_file(csv_path, text)) throw StudyError("cannot read " + csv_path);
      for (RunRow& r : parse_runs_csv(study, text, csv_path)) {
        if (!in_shard(r.sample, info.shard, info.shards)) {
          throw StudyError(csv_path + ": sample " + std::to_string(r.sample) +
                           " does not belong to shard " + std::to_string(info.shard) + "/" +
                           std::to_string(info.shards));
        }
        rows.push_back(std::move(r));
      }
    }
    if (static_cast<int>(seen.size()) != first->shards) {
      std::string missing;
      for (int s = 1; s <= first->shards; ++s) {
        if (!seen.count(s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
      }
      throw StudyError("study merge: missing shard(s) " + missing + " of " +
                       std::to_string(first->shards));
    }
    const auto expected =
        static_cast<std::size_t>(study.total_samples()) * study.controllers.size();
    if (rows.size() != expected) {
      throw StudyError("study merge: " + std::to_string(rows.size()) + " rows; expected " +
                       std::to_string(expected));
    }
  } catch (const StudyError& e) {
    error(e.what());
    return kExitBadInput;
  }
  sort_rows(study, rows);
  if (!make_directory(options.out_dir)) return kExitOutputError;
  return finish(study, rows, options.out_dir, false, options.quiet, options.no_plots);
}

}  // namespace rovsmc::cli
