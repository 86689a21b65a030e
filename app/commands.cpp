#include "commands.hpp"
#include "messages.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "interrupt.hpp"
#include "launcher.hpp"
#include "progress.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/metrics_json.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"
#include "rovsmc/vehicle_report.hpp"

namespace rovsmc::cli {

namespace {

namespace fs = std::filesystem;

// The scenario of `source`, its sanity warnings not printed.
Scenario parse(const ScenarioSource& source) {
  WorkLimits limits = source.force ? WorkLimits::none() : WorkLimits{};
  limits.allowed_plugins = source.allowed_plugins;
  return source.file.empty() ? default_scenario_with(source.overrides, limits)
                             : load_scenario(source.file, source.overrides, limits);
}

// The scenario of `source`; its sanity warnings are printed on stderr (the run goes on).
Scenario load(const ScenarioSource& source) {
  Scenario s = parse(source);
  for (const ScenarioWarning& w : s.warnings) warning(w.text());
  return s;
}

std::string source_name(const ScenarioSource& source) {
  return source.file.empty() ? std::string("(built-in paper scenario)") : source.file;
}

// The controllers to run, in the order asked; throws ScenarioError for an unknown name.
std::vector<const NamedController*> select(const Scenario& scenario,
                                           const std::vector<std::string>& names) {
  std::vector<const NamedController*> out;
  if (names.empty()) {
    for (const NamedController& c : scenario.controllers) out.push_back(&c);
    return out;
  }
  for (const std::string& name : names) {
    const NamedController* c = scenario.find(name);
    if (c == nullptr) {
      std::vector<std::string> known;
      for (const NamedController& k : scenario.controllers) known.push_back(k.name);
      throw ScenarioError("--controller " + name + ": no such controller in the scenario" +
                          did_you_mean(name, known));
    }
    bool repeated = false;
    for (const NamedController* seen : out) repeated = repeated || seen == c;
    if (!repeated) out.push_back(c);
  }
  return out;
}

// `rovsmc compare`'s scenario: `source` with, for each of `names` that is not a controller of
// the scenario but a preset's name, the override `controllers.NAME={}` (the reader gives a
// controller named after a preset that preset's keys). Throws ScenarioError for fewer than two
// names, a repeated one, one that is neither, or the open loop (it tracks nothing).
ScenarioSource with_presets(const ScenarioSource& source, const std::vector<std::string>& names) {
  if (names.size() < 2) {
    throw ScenarioError("--controller: " + std::to_string(names.size()) +
                        (names.size() == 1 ? " controller" : " controllers") +
                        " given; allowed: at least two (each a controller of the scenario or a "
                        "preset), each once");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (names[i] == names[j]) {
        throw ScenarioError("--controller " + names[i] +
                            ": given twice; allowed: each controller once");
      }
    }
  }
  const std::string open_loop = name(PresetId::open_loop);
  const Scenario scenario = parse(source);  // load() prints its warnings, once
  ScenarioSource out = source;
  for (const std::string& n : names) {
    if (scenario.find(n) != nullptr) continue;
    if (n != open_loop && preset(n)) {
      out.overrides.push_back("controllers." + n + "={}");
      continue;
    }
    std::vector<std::string> known;
    for (const NamedController& c : scenario.controllers) known.push_back(c.name);
    for (const Named<PresetId>& p : kPresetNames) {
      if (p.value != PresetId::open_loop && scenario.find(p.name) == nullptr) {
        known.emplace_back(p.name);
      }
    }
    throw ScenarioError("--controller " + n + ": " +
                        (n == open_loop
                             ? std::string("the open loop tracks nothing (no estimator, no law)")
                             : "neither a controller of " + source_name(source) + " nor a preset") +
                        did_you_mean(n, known));
  }
  return out;
}

// Refuses an open-loop controller of the scenario: a comparison is of closed loops.
void refuse_open_loop(const std::vector<const NamedController*>& controllers) {
  for (const NamedController* c : controllers) {
    if (c->parameters.open_loop.enabled) {
      throw ScenarioError("--controller " + c->name +
                          ": an open-loop controller (preset: open_loop) tracks nothing; "
                          "allowed: closed-loop controllers (an estimator and a law)");
    }
  }
}

// The paper's three controllers, antsmc, ntsmc and smc, in that order; a scenario without one of
// them is refused with the names it needs and the names it has.
std::vector<const NamedController*> paper_controllers(const Scenario& scenario,
                                                      const std::string& source) {
  std::vector<std::string> needed;
  for (const PresetId id : kPaperPresets) needed.emplace_back(name(id));
  std::string missing, has;
  for (const std::string& name : needed) {
    if (scenario.find(name) == nullptr) missing += (missing.empty() ? "" : ", ") + name;
  }
  if (missing.empty()) return select(scenario, needed);
  for (const NamedController& c : scenario.controllers) has += (has.empty() ? "" : ", ") + c.name;
  throw ScenarioError(source +
                      ": controllers: rovsmc paper runs the paper's three controllers, named "
                      "antsmc, ntsmc and smc (Section IV); this scenario has " +
                      has + " (missing: " + missing +
                      "); name them so in its controllers section, or run its own controllers "
                      "with `rovsmc run`");
}

// Forwards log rows to the CSV and, on a terminal, shows which run is going and how far.
class ProgressLog final : public LogSink {
 public:
  ProgressLog(CsvLog& csv, const std::string& label, double duration, bool show)
      : csv_(csv), progress_(label, duration, "s", show) {}
  void write(const LogRow& row) override {
    csv_.write(row);
    progress_.update(row.t);
  }
  bool stop_requested() const override { return interrupted(); }
  void done() { progress_.clear(); }

 private:
  CsvLog& csv_;
  Progress progress_;
};

// Simulates one controller, streaming its CSV to `csv_path`. On a numerical failure or an
// interruption the rows so far are kept as NAME.partial.csv and the reason is reported.
RunRecord run_one(const Scenario& scenario, const std::string& name,
                  const ControllerParameters& controller, const ControllerSampling& sampling,
                  const std::string& csv_path, const std::string& progress_label, bool quiet) {
  const ClosedLoop loop(scenario.loop_for({name, controller, sampling}));
  const auto start = std::chrono::steady_clock::now();
  CsvLog csv(csv_path, CsvColumns::of(loop.parameters(), scenario.simulation));
  ProgressLog log(csv, progress_label, scenario.simulation.duration,
                  !quiet && stderr_is_terminal());
  SimulationResult result = simulate(loop, scenario.initial, scenario.simulation, &log);
  log.done();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.ok) {
    csv.commit();
    if (!quiet) std::printf("%s: wrote %s (%.2f s)\n", name.c_str(), csv_path.c_str(), seconds);
  } else if (result.interrupted) {
    const std::string partial = csv.commit_partial();
    error("controller '" + name + "' interrupted by " + interrupt_name() +
          " at t = " + format_double(result.final_time) + " s; rows up to then in " + partial);
  } else {
    const std::string partial = csv.commit_partial();
    error("controller '" + name + "' failed numerically " +
          describe(result.fault, scenario.simulation.divergence_limit) + "; rows up to then in " +
          partial);
  }
  return {name, std::move(result), sampling};
}

bool make_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) error("cannot create output directory '" + dir.string() + "': " + ec.message());
  return !ec;
}

bool all_ok(const std::vector<RunRecord>& records) {
  for (const RunRecord& r : records) {
    if (!r.result.ok) return false;
  }
  return true;
}

// metrics.json, or metrics.partial.json if the command was interrupted (some runs missing or
// cut short); the other name, from an earlier invocation, is removed so it cannot be taken
// for this one's. Returns the path written.
std::string write_metrics(const fs::path& dir, const std::string& json) {
  const bool partial = interrupted();
  const fs::path path = dir / (partial ? "metrics.partial.json" : "metrics.json");
  write_file_atomically(path.string(), json);
  std::error_code ignored;
  fs::remove(dir / (partial ? "metrics.json" : "metrics.partial.json"), ignored);
  return path.string();
}

int interrupted_status(const std::string& metrics_path) {
  error(std::string("interrupted by ") + interrupt_name() + "; completed runs and the " +
        "partial one are in " + metrics_path + " (marked partial)");
  return interrupted_exit_status();
}

// The plot script on DIR: `rovsmc paper`'s or `rovsmc run`'s figures, or with `compare` those
// of `rovsmc compare`.
int figures(const std::string& dir, bool figures_only, bool compare, bool quiet) {
  std::vector<std::string> args{dir};
  if (figures_only) args.emplace_back("--figures-only");
  if (compare) args.emplace_back("--compare");
  if (quiet) args.emplace_back("--quiet");
  // The script reports its own errors; its status 2 is bad input (a missing or malformed
  // file, or numpy/matplotlib missing), anything else an output failure.
  std::string why;
  const int status = run_python(plot_script(), args, why);
  if (status == 0) return kExitOk;
  if (!why.empty()) {
    error("cannot draw the figures: " + why +
          "; the figures need Debian's python3 with python3-matplotlib (scripts/install-deps)");
  }
  return status == 2 ? kExitBadInput : kExitOutputError;
}

// `rovsmc run` and `rovsmc compare`: simulates `controllers` one after the other into
// DIR/NAME.csv and writes DIR/metrics.json. Returns the exit status (kExitOk when every run
// completed).
int run_and_write(const Scenario& scenario, const std::vector<const NamedController*>& controllers,
                  const fs::path& dir, const std::string& source, bool quiet) {
  if (!make_directory(dir)) return kExitOutputError;

  install_interrupt_handlers();
  std::vector<RunRecord> records;
  std::string metrics_path;
  try {
    for (std::size_t i = 0; i < controllers.size() && !interrupted(); ++i) {
      const NamedController& c = *controllers[i];
      const std::string label =
          "[" + std::to_string(i + 1) + "/" + std::to_string(controllers.size()) + "] " + c.name;
      records.push_back(run_one(scenario, c.name, c.parameters, c.sampling,
                                (dir / (c.name + ".csv")).string(), label, quiet));
    }
    metrics_path = write_metrics(dir, metrics_json(records, scenario.simulation, source,
                                                   std::nullopt, scenario.loop.thrusters));
    if (!quiet && !interrupted()) std::printf("wrote %s\n", metrics_path.c_str());
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  }
  if (interrupted()) return interrupted_status(metrics_path);
  return all_ok(records) ? kExitOk : kExitNumericalFailure;
}

// `rovsmc paper` and `rovsmc compare` after their runs: DIR/figures and DIR/report.md, or with
// `no_plots` a note of what was written (`data`: the CSVs) and how to draw them later.
int draw_report(const fs::path& dir, const std::string& data, bool compare, bool no_plots,
                bool quiet) {
  const std::string metrics = (dir / "metrics.json").string();
  if (no_plots) {
    if (!quiet) {
      std::printf("wrote %s and %s (no figures: rovsmc plot%s %s draws them)\n", data.c_str(),
                  metrics.c_str(), compare ? " --compare" : "", dir.string().c_str());
    }
    return kExitOk;
  }
  std::fflush(stdout);  // what the runs wrote before what the script writes, in a pipe too
  const int status = figures(dir.string(), false, compare, quiet);
  if (interrupted()) {
    // The simulations and metrics.json are complete; the figures script was stopped too (it
    // shares the terminal's process group) or finished.
    error(std::string("interrupted by ") + interrupt_name() + " while drawing the figures; " +
          data + " and metrics.json are complete, redraw with `rovsmc plot" +
          (compare ? " --compare " : " ") + dir.string() + "`");
    return interrupted_exit_status();
  }
  if (status == kExitOk && !quiet) {
    std::printf("wrote %s, %s and %s\n", (dir / "report.md").string().c_str(),
                (dir / "figures").string().c_str(), metrics.c_str());
  }
  return status;
}

}  // namespace

int run_command(const RunOptions& options) {
  Scenario scenario;
  std::vector<const NamedController*> controllers;
  try {
    scenario = load(options.scenario);
    controllers = select(scenario, options.controllers);
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
  return run_and_write(scenario, controllers, fs::path(options.out_dir),
                       source_name(options.scenario), options.quiet);
}

int compare_command(const CompareOptions& options) {
  Scenario scenario;
  std::vector<const NamedController*> controllers;
  try {
    scenario = load(with_presets(options.scenario, options.controllers));
    controllers = select(scenario, options.controllers);
    refuse_open_loop(controllers);
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
  const fs::path dir(options.out_dir);
  const int status =
      run_and_write(scenario, controllers, dir, source_name(options.scenario), options.quiet);
  if (status != kExitOk) return status;
  std::string csvs;
  for (const NamedController* c : controllers) {
    csvs += (csvs.empty() ? "" : ", ") + (dir / (c->name + ".csv")).string();
  }
  return draw_report(dir, csvs, true, options.no_plots, options.quiet);
}

int paper_command(const PaperOptions& options) {
  // The paper's six simulations (Section IV): ANTSMC, NTSMC and SMC with sgn switching, then
  // each with the boundary layer of eq. (65).
  Scenario scenario;
  std::vector<const NamedController*> controllers;
  try {
    scenario = load(options.scenario);
    controllers = paper_controllers(scenario, source_name(options.scenario));
    if (!(options.boundary_layer > 0.0) || !std::isfinite(options.boundary_layer)) {
      throw ScenarioError("--boundary-layer " + format_double(options.boundary_layer) +
                          ": out of range; allowed: a finite Delta > 0 (eq. 65)");
    }
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
  const fs::path dir(options.out_dir);
  const fs::path data = dir / "data";
  if (!make_directory(data)) return kExitOutputError;

  install_interrupt_handlers();
  std::vector<RunRecord> records;
  std::string metrics_path;
  try {
    int index = 0;
    for (const bool boundary_layer : {false, true}) {
      for (const NamedController* c : controllers) {
        if (interrupted()) break;
        ControllerParameters parameters = c->parameters;
        std::string name = c->name;
        if (boundary_layer) {
          parameters.law.boundary_layer.setConstant(options.boundary_layer);
          name += "_bl";
        }
        const std::string label = "[" + std::to_string(++index) + "/6] " + name;
        records.push_back(run_one(scenario, name, parameters, c->sampling,
                                  (data / (name + ".csv")).string(), label, options.quiet));
      }
    }
    metrics_path =
        write_metrics(dir, metrics_json(records, scenario.simulation, source_name(options.scenario),
                                        options.boundary_layer, scenario.loop.thrusters));
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  }
  if (interrupted()) return interrupted_status(metrics_path);
  if (!all_ok(records)) return kExitNumericalFailure;
  return draw_report(dir, data.string(), false, options.no_plots, options.quiet);
}

int plot_command(const PlotOptions& options) {
  // `rovsmc paper`'s DIR/data/*.csv, or `rovsmc run`'s DIR/NAME.csv and DIR/metrics.json.
  std::error_code ec;
  if (!fs::is_directory(fs::path(options.dir) / "data", ec) &&
      !fs::is_regular_file(fs::path(options.dir) / "metrics.json", ec)) {
    error("'" + options.dir + "' has neither data/ nor metrics.json; run `rovsmc paper --out " +
          options.dir + "` or `rovsmc run --out " + options.dir + "` first");
    return kExitBadInput;
  }
  return figures(options.dir, options.figures_only, options.compare, options.quiet);
}

int scenario_command(const ScenarioSource& source) {
  try {
    std::cout << to_yaml(load(source));
    return kExitOk;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
}

int check_command(const ScenarioSource& source) {
  try {
    const Scenario s = load(source);
    std::string names;
    for (const NamedController& c : s.controllers) names += (names.empty() ? "" : ", ") + c.name;
    const std::int64_t rows = s.simulation.steps() / s.simulation.log_every() + 1;
    std::printf(
        "%s: ok: %zu controller(s) (%s); %lld RK4 steps, %lld log rows (CSV about %.3g MB) "
        "each\n",
        source.file.c_str(), s.controllers.size(), names.c_str(),
        static_cast<long long>(s.simulation.steps()), static_cast<long long>(rows),
        estimated_csv_bytes(s.simulation) / 1e6);
    return kExitOk;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
}

int vehicle_command(const VehicleOptions& options) {
  try {
    const Scenario s = load(options.scenario);
    std::cout << (options.json ? vehicle_report_json(s.loop.plant, s.loop.thrusters)
                               : vehicle_report_text(s.loop.plant, s.loop.thrusters));
    return kExitOk;
  } catch (const UnactuatedLayoutError& e) {
    // The one place a user can see why: B, its singular values and what it cannot reach,
    // then the refusal.
    if (!options.json) std::cout << unactuated_layout_text(*e.thrusters) << std::flush;
    error(e.what());
    return kExitBadInput;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
}

}  // namespace rovsmc::cli
