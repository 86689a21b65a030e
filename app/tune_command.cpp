#include "tune_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "interrupt.hpp"
#include "launcher.hpp"
#include "messages.hpp"
#include "progress.hpp"
#include "rovsmc/output_file.hpp"
#include "tune.hpp"

namespace rovsmc::cli {

namespace {

namespace fs = std::filesystem;

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::string rate_text(const std::optional<Evaluation>& e) {
  if (!e || e->samples.empty()) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%",
                100.0 * static_cast<double>(e->successes) / static_cast<double>(e->samples.size()));
  return text;
}

// Draws DIR/figures/*.png. Not fatal: the tuning's numbers stand without its figures. A failure
// is reported with the script's own message (python/rovsmc_tune_plot.py: a missing module, a bad
// file, a file it cannot write), not a guess at its cause.
void plot(const std::string& dir, bool quiet) {
  std::vector<std::string> args{dir};
  if (quiet) args.emplace_back("--quiet");
  if (const std::optional<std::string> what = run_figures_script(tune_plot_script(), args)) {
    warning("figures skipped: " + *what +
            "; tuned.yaml, history.csv and the summaries are complete");
  }
}

}  // namespace

int tune_command(const TuneCommandOptions& options) {
  if (options.keys) {
    std::cout << tuning_keys_markdown();
    return kExitOk;
  }
  Tuning tuning;
  try {
    if (options.threads < 0) {
      throw TuningError("--threads " + std::to_string(options.threads) +
                        ": out of range; allowed: 0 (every core) or N >= 1");
    }
    if (options.max_evaluations != TuneCommandOptions::kEvaluationsOfTheFile &&
        !max_evaluations_key().accepts(static_cast<double>(options.max_evaluations))) {
      throw TuningError("--max-evaluations " + std::to_string(options.max_evaluations) +
                        ": out of range; allowed: " + std::string(max_evaluations_key().allowed));
    }
    WorkLimits limits;
    limits.allowed_plugins = options.allowed_plugins;
    tuning = load_tuning(options.file, limits);
  } catch (const TuningError& e) {
    error(e.what());
    return kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    error("cannot create output directory '" + options.out_dir + "': " + ec.message());
    return kExitOutputError;
  }
  TuneOptions run;
  const long long hardware = std::max(1u, std::thread::hardware_concurrency());
  run.threads = static_cast<int>(
      options.threads == 0 ? hardware : std::min<long long>(options.threads, hardware));
  if (options.max_evaluations != TuneCommandOptions::kEvaluationsOfTheFile) {
    run.max_evaluations = options.max_evaluations;
  }
  run.stop = &interrupted;
  const std::int64_t budget = run.max_evaluations.value_or(tuning.max_evaluations);
  install_interrupt_handlers();
  Progress bar("", static_cast<double>(budget), "evaluations",
               !options.quiet && stderr_is_terminal());
  run.on_evaluation = [&](const Evaluation& e, const Evaluation& best) {
    bar.set_label("best " + short_number(best.feasible ? best.objective : best.score) +
                  (best.feasible ? " (feasible, #" : " (score, infeasible, #") +
                  std::to_string(best.index) + "),");
    bar.update(static_cast<double>(e.index), true);
  };
  TuneResult result;
  try {
    result = tune(tuning, run);
  } catch (const TuningError& e) {
    bar.clear();
    error(e.what());
    return kExitBadInput;
  }
  bar.finish();
  try {
    write_tune_outputs(tuning, result, options.out_dir);
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  }
  const fs::path dir(options.out_dir);
  if (result.interrupted) {
    error(std::string("interrupted (") + interrupt_name() + ") after " +
          std::to_string(result.history.size()) + " evaluations; wrote " +
          (result.history.empty()
               ? std::string()
               : (dir / "tuned.partial.yaml").string() + " (the best so far), ") +
          (dir / "history.partial.csv").string() + " and " + (dir / "summary.partial.md").string() +
          " (marked partial)");
    return interrupted_exit_status();
  }
  if (!options.no_plots) plot(options.out_dir, options.quiet);
  if (!options.quiet) {
    const Evaluation& start = result.history.front();
    const Evaluation& best = result.history[result.best];
    std::printf(
        "%zu evaluations (stopped: %s); best: evaluation %lld, objective %s (start %s), %s\n",
        result.history.size(), result.stop_reason.c_str(), static_cast<long long>(best.index),
        short_number(best.objective).c_str(), short_number(start.objective).c_str(),
        best.feasible ? "feasible" : "NOT feasible");
    if (tuning.held_out > 0) {
      std::printf("held-out success rate: %s at the start, %s tuned (%lld samples)\n",
                  rate_text(result.held_out_start).c_str(), rate_text(result.held_out_best).c_str(),
                  static_cast<long long>(tuning.held_out));
    }
    std::printf("wrote %s/tuned.yaml, history.csv, summary.json, summary.md\n",
                options.out_dir.c_str());
  }
  return kExitOk;
}

}  // namespace rovsmc::cli
