// rovsmc: simulate the output-feedback sliding-mode closed loop of Wang, Gu, Gao and Zhu.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <iostream>

#include "commands.hpp"
#include "messages.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/study.hpp"
#include "study_command.hpp"
#include "tune.hpp"
#include "tune_command.hpp"

namespace {

void add_force_option(CLI::App& command, rovsmc::cli::ScenarioSource& source) {
  command.add_flag("--force", source.force,
                   "Run even beyond the work limits (1e9 RK4 steps or a 2 GB CSV per "
                   "controller)");
}

// --allow-plugin PATH: the plugin libraries a scenario may load (docs/plugins.md).
void add_plugin_option(CLI::App& command, std::vector<std::string>& allowed) {
  command.add_option("--allow-plugin", allowed,
                     "Allow the scenario's controllers.NAME.plugin library at PATH to be loaded "
                     "(repeatable): loading a plugin runs its code, so a file never loads one "
                     "by itself (docs/plugins.md)");
}

void add_scenario_options(CLI::App& command, rovsmc::cli::ScenarioSource& source) {
  command.add_option("--scenario", source.file,
                     "Scenario YAML file (default: the paper's Section IV, built in)");
  std::string vehicles;
  for (const std::string& name : rovsmc::builtin_vehicle_names()) {
    vehicles += (vehicles.empty() ? "" : ", ") + name;
  }
  command.add_option("--set", source.overrides,
                     "Override one scenario key, KEY.PATH=VALUE (repeatable), for example "
                     "--set controllers.ntsmc.law.alpha=7/5, --set vehicle=NAME_OR_PATH (built "
                     "in: " +
                         vehicles + "), --set thrusters.layout.NAME.max_forward=2");
  add_force_option(command, source);
  add_plugin_option(command, source.allowed_plugins);
}

// --out, --no-plots and --quiet of a command that writes `data` and metrics.json, then draws the
// figures and report.md (`redraw` draws them later).
void add_report_options(CLI::App& command, std::string& out_dir, bool& no_plots, bool& quiet,
                        const std::string& data, const std::string& redraw) {
  command.add_option("--out", out_dir, "Output directory")->capture_default_str();
  command.add_flag("--no-plots", no_plots,
                   "Write " + data + " and metrics.json only (no figures, no report.md; draw " +
                       "them later with `" + redraw + "`)");
  command.add_flag("--quiet,-q", quiet, "Print nothing on success");
}

// `rovsmc fly`: CLI11 would only say that a subcommand is required. Name the word, suggest the
// closest command and list them all.
bool refuse_unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-' || argv[1][0] == '\0') return false;
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands({})) {
    if (command->get_name() == word) return false;
    names.push_back(command->get_name());
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string hint = rovsmc::did_you_mean(word, names);
  if (hint.rfind("; allowed:", 0) == 0) hint.clear();  // no close match: the list says it
  std::cerr << "rovsmc: error: '" << word << "' is not a rovsmc command" << hint
            << "\ncommands: " << list << " (rovsmc --help, rovsmc COMMAND --help)\n";
  return true;
}

// The command the command line names: argv[1]'s subcommand, or `study merge`; null for none.
const CLI::App* named_command(const CLI::App& app, int argc, char** argv, int& first_argument) {
  const CLI::App* command = nullptr;
  first_argument = 1;
  for (const CLI::App* c = &app; first_argument < argc;) {
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : c->get_subcommands({})) {
      if (s->get_name() == argv[first_argument]) sub = s;
    }
    if (sub == nullptr) break;
    command = c = sub;
    ++first_argument;
  }
  return command;
}

// "study merge": the words that name `command` after "rovsmc"; empty for the app itself.
std::string command_words(const CLI::App* command) {
  std::string words;
  for (const CLI::App* c = command; c != nullptr && c->get_parent() != nullptr;
       c = c->get_parent()) {
    words = c->get_name() + (words.empty() ? "" : " " + words);
  }
  return words;
}

// `rovsmc run --scenaro f.yaml`: CLI11 would say that "f.yaml --scenaro" were not expected.
// Name the option and the command, and suggest the closest of the command's options. Empty when
// every option from argv[first] on is one of the command's.
std::string unknown_option(const CLI::App& command, int first, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::Option* o : command.get_options()) {
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
    for (const std::string& n : o->get_snames()) names.push_back("-" + n);
  }
  for (int i = first; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--") break;  // the rest are positionals
    // An option (not a negative number, a value): "--name", "--name=value", "-q".
    if (argument.size() < 2 || argument[0] != '-' ||
        std::isdigit(static_cast<unsigned char>(argument[1])) != 0 || argument[1] == '.') {
      continue;
    }
    const std::string name = argument.substr(0, argument.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::string words = command_words(&command);
    return "'" + name + "' is not an option of `rovsmc " + words + "`" +
           rovsmc::did_you_mean(name, names) + " (rovsmc " + words + " --help)";
  }
  return {};
}

// A usage error as every other error: "rovsmc: error: ...", exit 2. --help and --version
// (CLI11's "errors" of status 0) print as CLI11 prints them.
int usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() == 0) {
    return app.exit(e) == 0 ? rovsmc::cli::kExitOk : rovsmc::cli::kExitBadInput;
  }
  int first = 1;
  const CLI::App* command = named_command(app, argc, argv, first);
  std::string text = command ? unknown_option(*command, first, argc, argv) : std::string();
  if (text.empty()) {
    const std::string words = command_words(command);
    text = std::string(e.what()) + " (rovsmc " + (words.empty() ? "" : words + " ") + "--help)";
  }
  rovsmc::cli::error(text);
  return rovsmc::cli::kExitBadInput;
}

// Every subcommand's options, filled in by CLI11, and which subcommand was given.
struct Commands {
  rovsmc::cli::RunOptions run;
  rovsmc::cli::PaperOptions paper;
  rovsmc::cli::CompareOptions compare;
  rovsmc::cli::PlotOptions plot;
  rovsmc::cli::ScenarioSource show;
  bool keys = false;
  rovsmc::cli::ScenarioSource check;
  rovsmc::cli::VehicleOptions vehicle;
  rovsmc::cli::StudyOptions study;
  rovsmc::cli::StudyMergeOptions merge;
  rovsmc::cli::TuneCommandOptions tune;
  CLI::App* run_cmd = nullptr;
  CLI::App* paper_cmd = nullptr;
  CLI::App* compare_cmd = nullptr;
  CLI::App* plot_cmd = nullptr;
  CLI::App* scenario_cmd = nullptr;
  CLI::App* check_cmd = nullptr;
  CLI::App* vehicle_cmd = nullptr;
  CLI::App* study_cmd = nullptr;
  CLI::App* merge_cmd = nullptr;
  CLI::App* tune_cmd = nullptr;
};

void add_simulation_commands(CLI::App& app, Commands& c) {
  c.run_cmd = app.add_subcommand(
      "run", "Simulate controllers; write DIR/NAME.csv per controller and DIR/metrics.json");
  add_scenario_options(*c.run_cmd, c.run.scenario);
  c.run_cmd->add_option("--controller", c.run.controllers,
                        "Controller to run (repeatable; default: every controller in the "
                        "scenario)");
  c.run_cmd->add_option("--out", c.run.out_dir, "Output directory")->capture_default_str();
  c.run_cmd->add_flag("--quiet,-q", c.run.quiet, "Print nothing on success");

  c.paper_cmd = app.add_subcommand(
      "paper",
      "Reproduce the paper: six runs (ANTSMC, NTSMC, SMC; sgn and boundary layer), "
      "DIR/data/*.csv, DIR/metrics.json, DIR/figures/fig03..fig19 (PNG, SVG; another vehicle: "
      "thrusters_RUN per run in place of the paper's thruster figures), DIR/report.md");
  add_scenario_options(*c.paper_cmd, c.paper.scenario);
  c.paper_cmd
      ->add_option("--boundary-layer", c.paper.boundary_layer,
                   "Delta of eq. (65) for the second set of runs")
      ->capture_default_str();
  add_report_options(*c.paper_cmd, c.paper.out_dir, c.paper.no_plots, c.paper.quiet, "data/",
                     "rovsmc plot DIR");

  c.plot_cmd = app.add_subcommand(
      "plot",
      "Redraw the figures and report.md of `rovsmc paper` from its CSVs, or draw the figures "
      "of each run of `rovsmc run` (DIR/figures), or with --compare those and report.md of "
      "`rovsmc compare`, no simulation");
  c.plot_cmd
      ->add_option("DIR", c.plot.dir,
                   "Output directory of `rovsmc paper`, `rovsmc run` or `rovsmc compare`")
      ->required();
  c.plot_cmd->add_flag("--figures-only", c.plot.figures_only, "Do not rewrite report.md");
  c.plot_cmd->add_flag("--compare", c.plot.compare,
                       "DIR is the output of `rovsmc compare` (or `rovsmc run`): draw its "
                       "comparison figures and report.md");
  c.plot_cmd->add_flag("--quiet,-q", c.plot.quiet, "Print nothing on success");

  c.compare_cmd = app.add_subcommand(
      "compare",
      "Compare controllers on one scenario: DIR/NAME.csv per controller, DIR/metrics.json, "
      "DIR/figures (tracking, estimate errors and thrusters of all of them) and DIR/report.md "
      "(one table of tracking, convergence, estimation and effort)");
  add_scenario_options(*c.compare_cmd, c.compare.scenario);
  std::string presets;
  for (const auto& p : rovsmc::kPresetNames) {
    if (p.value != rovsmc::PresetId::open_loop) {
      presets += (presets.empty() ? "" : ", ") + std::string(p.name);
    }
  }
  c.compare_cmd->add_option(
      "--controller", c.compare.controllers,
      "Controller to compare (repeatable, at least two, each once): one of the "
      "scenario's, or a preset (" +
          presets + ") the scenario does not have");
  add_report_options(*c.compare_cmd, c.compare.out_dir, c.compare.no_plots, c.compare.quiet,
                     "the CSVs", "rovsmc plot --compare DIR");
}

void add_scenario_commands(CLI::App& app, Commands& c) {
  c.scenario_cmd = app.add_subcommand(
      "scenario", "Print the resolved scenario as YAML (reads back with --scenario)");
  add_scenario_options(*c.scenario_cmd, c.show);
  c.scenario_cmd->add_flag("--keys", c.keys,
                           "Print every scenario key with its unit, default and allowed range "
                           "as Markdown instead (docs/scenario-keys.md)");

  c.check_cmd = app.add_subcommand("check", "Validate a scenario file without running it");
  c.check_cmd->add_option("FILE", c.check.file, "Scenario YAML file")->required();
  c.check_cmd->add_option("--set", c.check.overrides, "Override one scenario key (repeatable)");
  add_force_option(*c.check_cmd, c.check);
  add_plugin_option(*c.check_cmd, c.check.allowed_plugins);

  c.vehicle_cmd = app.add_subcommand(
      "vehicle",
      "Print the scenario's vehicle (the plant): parameters with units, every thruster, B, B+, "
      "the rank of B and the force or moment each DOF can reach alone within the limits");
  add_scenario_options(*c.vehicle_cmd, c.vehicle.scenario);
  c.vehicle_cmd->add_flag("--json", c.vehicle.json,
                          "JSON instead of text (keys: README.md, The command line)");
}

void add_study_commands(CLI::App& app, Commands& c) {
  c.study_cmd = app.add_subcommand(
      "study",
      "Robustness study (Monte Carlo, sweeps): run every sample for every controller; write "
      "DIR/runs.csv, DIR/summary.json, DIR/summary.md, DIR/figures (docs/studies.md)");
  CLI::App& study = *c.study_cmd;
  study.add_option("FILE", c.study.file, "Study YAML file");
  study.add_option("--samples", c.study.samples,
                   "Override the study file's sample count, " + rovsmc::kStudySamples.allowed());
  study.add_option("--threads", c.study.threads,
                   "Worker threads (default: every core; at most one per core and sample)");
  study.add_option("--out", c.study.out_dir, "Output directory")->capture_default_str();
  study.add_option("--shard", c.study.shard,
                   "Run only samples i with i mod N = I-1 and write a shard for "
                   "`rovsmc study merge`, I/N");
  study.add_flag("--no-plots", c.study.no_plots, "Do not draw DIR/figures");
  study.add_flag("--quiet,-q", c.study.quiet, "Print nothing on success, no progress bar");
  add_plugin_option(study, c.study.allowed_plugins);
  study.require_subcommand(0, 1);
  c.merge_cmd = study.add_subcommand(
      "merge", "Merge the shards of `rovsmc study --shard I/N` into one study's outputs");
  c.merge_cmd->add_option("--out", c.merge.out_dir,
                          "Output directory (without --out: the first positional, DIR_OUT)");
  c.merge_cmd->add_option("SHARD_DIR", c.merge.shard_dirs,
                          "[DIR_OUT] SHARD_DIR...: the shard output directories");
  c.merge_cmd->add_flag("--no-plots", c.merge.no_plots, "Do not draw DIR/figures");
  c.merge_cmd->add_flag("--quiet,-q", c.merge.quiet, "Print nothing on success");
  add_plugin_option(*c.merge_cmd, c.merge.allowed_plugins);
}

void add_tune_command(CLI::App& app, Commands& c) {
  c.tune_cmd = app.add_subcommand(
      "tune",
      "Tune a controller's gains against a specification over model error (NLopt); write "
      "DIR/tuned.yaml, DIR/history.csv, DIR/summary.json, DIR/summary.md, DIR/figures "
      "(docs/tuning.md)");
  CLI::App& tune = *c.tune_cmd;
  tune.add_option("FILE", c.tune.file, "Tuning YAML file");
  tune.add_option("--threads", c.tune.threads,
                  "Worker threads per evaluation (default: every core; at most one per sample)");
  tune.add_option("--out", c.tune.out_dir, "Output directory")->capture_default_str();
  tune.add_option("--max-evaluations", c.tune.max_evaluations,
                  "Override the file's " + std::string(rovsmc::max_evaluations_key().path) + ", " +
                      std::string(rovsmc::max_evaluations_key().allowed));
  tune.add_flag("--no-plots", c.tune.no_plots, "Do not draw DIR/figures");
  tune.add_flag("--keys", c.tune.keys,
                "Print every tuning file key with its default and allowed values as Markdown "
                "(docs/tuning.md)");
  tune.add_flag("--quiet,-q", c.tune.quiet, "Print nothing on success, no progress bar");
  add_plugin_option(tune, c.tune.allowed_plugins);
}

int dispatch(const Commands& c) {
  using namespace rovsmc::cli;
  if (*c.run_cmd) return run_command(c.run);
  if (*c.paper_cmd) return paper_command(c.paper);
  if (*c.compare_cmd) return compare_command(c.compare);
  if (*c.plot_cmd) return plot_command(c.plot);
  if (*c.scenario_cmd && c.keys) return (std::cout << rovsmc::scenario_keys_markdown(), kExitOk);
  if (*c.scenario_cmd) return scenario_command(c.show);
  if (*c.check_cmd) return check_command(c.check);
  if (*c.vehicle_cmd) return vehicle_command(c.vehicle);
  if (*c.merge_cmd) return study_merge_command(c.merge);
  if (*c.study_cmd) return study_command(c.study);
  if (*c.tune_cmd) return tune_command(c.tune);
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rovsmc::cli;
  CLI::App app{
      "rovsmc: output-feedback adaptive terminal sliding-mode control of a 4-DOF ROV\n"
      "(Wang, Gu, Gao, Zhu). Exit status: 0 ok, 1 cannot write output, 2 bad input,\n"
      "3 numerical failure, 130/143 interrupted by SIGINT/SIGTERM (outputs marked partial).",
      "rovsmc"};
  app.set_version_flag("--version", std::string("rovsmc ") + ROVSMC_VERSION);
  app.require_subcommand(1);
  Commands commands;
  add_simulation_commands(app, commands);
  add_scenario_commands(app, commands);
  add_study_commands(app, commands);
  add_tune_command(app, commands);

  if (refuse_unknown_command(app, argc, argv)) return kExitBadInput;
  try {
    app.parse(argc, argv);
    if (*commands.study_cmd && !*commands.merge_cmd && commands.study.file.empty()) {
      throw CLI::RequiredError("FILE");
    }
    if (*commands.tune_cmd && !commands.tune.keys && commands.tune.file.empty()) {
      throw CLI::RequiredError("FILE");
    }
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e, argc, argv);
  }
  return dispatch(commands);
}
