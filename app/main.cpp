// rovsmc: simulate the output-feedback sliding-mode closed loop of Wang, Gu, Gao and Zhu.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "rovsmc/scenario.hpp"
#include "study_command.hpp"

namespace {

void add_force_option(CLI::App& command, rovsmc::cli::ScenarioSource& source) {
  command.add_flag("--force", source.force,
                   "Run even beyond the work limits (1e9 RK4 steps or a 2 GB CSV per "
                   "controller)");
}

void add_scenario_options(CLI::App& command, rovsmc::cli::ScenarioSource& source) {
  command.add_option("--scenario", source.file,
                     "Scenario YAML file (default: the paper's Section IV, built in)");
  command.add_option("--set", source.overrides,
                     "Override one scenario key, KEY.PATH=VALUE (repeatable), for example "
                     "--set controllers.ntsmc.law.alpha=7/5");
  add_force_option(command, source);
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

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Simulate controllers; write DIR/NAME.csv per controller and DIR/metrics.json");
  add_scenario_options(*run_cmd, run.scenario);
  run_cmd->add_option("--controller", run.controllers,
                      "Controller to run (repeatable; default: every controller in the scenario)");
  run_cmd->add_option("--out", run.out_dir, "Output directory")->capture_default_str();
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");

  PaperOptions paper;
  CLI::App* paper_cmd = app.add_subcommand(
      "paper",
      "Reproduce the paper: six runs (ANTSMC, NTSMC, SMC; sgn and boundary layer), "
      "DIR/data/*.csv, DIR/metrics.json, DIR/figures/fig03..fig19 (PNG, SVG), DIR/report.md");
  add_scenario_options(*paper_cmd, paper.scenario);
  paper_cmd->add_option("--out", paper.out_dir, "Output directory")->capture_default_str();
  paper_cmd
      ->add_option("--boundary-layer", paper.boundary_layer,
                   "Delta of eq. (65) for the second set of runs")
      ->capture_default_str();
  paper_cmd->add_flag("--quiet,-q", paper.quiet, "Print nothing on success");

  PlotOptions plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "Redraw the figures and report.md of `rovsmc paper` from its CSVs, no simulation");
  plot_cmd->add_option("DIR", plot.dir, "Output directory of `rovsmc paper`")->required();
  plot_cmd->add_flag("--figures-only", plot.figures_only, "Do not rewrite report.md");
  plot_cmd->add_flag("--quiet,-q", plot.quiet, "Print nothing on success");

  ScenarioSource show;
  CLI::App* scenario_cmd = app.add_subcommand(
      "scenario", "Print the resolved scenario as YAML (reads back with --scenario)");
  add_scenario_options(*scenario_cmd, show);
  bool keys = false;
  scenario_cmd->add_flag("--keys", keys,
                         "Print every scenario key with its unit, default and allowed range as "
                         "Markdown instead (docs/scenario-keys.md)");

  ScenarioSource check;
  CLI::App* check_cmd = app.add_subcommand("check", "Validate a scenario file without running it");
  check_cmd->add_option("FILE", check.file, "Scenario YAML file")->required();
  check_cmd->add_option("--set", check.overrides, "Override one scenario key (repeatable)");
  add_force_option(*check_cmd, check);

  StudyOptions study;
  CLI::App* study_cmd = app.add_subcommand(
      "study",
      "Robustness study (Monte Carlo, sweeps): run every sample for every controller; write "
      "DIR/runs.csv, DIR/summary.json, DIR/summary.md, DIR/figures (docs/studies.md)");
  study_cmd->add_option("FILE", study.file, "Study YAML file");
  study_cmd->add_option("--samples", study.samples,
                        "Override the study file's sample count, N >= 1");
  study_cmd->add_option("--threads", study.threads,
                        "Worker threads (default: every core; at most one per core and sample)");
  study_cmd->add_option("--out", study.out_dir, "Output directory")->capture_default_str();
  study_cmd->add_option("--shard", study.shard,
                        "Run only samples i with i mod N = I-1 and write a shard for "
                        "`rovsmc study merge`, I/N");
  study_cmd->add_flag("--no-plots", study.no_plots, "Do not draw DIR/figures");
  study_cmd->add_flag("--quiet,-q", study.quiet, "Print nothing on success, no progress bar");
  study_cmd->require_subcommand(0, 1);
  StudyMergeOptions merge;
  CLI::App* merge_cmd = study_cmd->add_subcommand(
      "merge", "Merge the shards of `rovsmc study --shard I/N` into one study's outputs");
  merge_cmd->add_option("--out", merge.out_dir,
                        "Output directory (without --out: the first positional, DIR_OUT)");
  merge_cmd->add_option("SHARD_DIR", merge.shard_dirs,
                        "[DIR_OUT] SHARD_DIR...: the shard output directories");
  merge_cmd->add_flag("--no-plots", merge.no_plots, "Do not draw DIR/figures");
  merge_cmd->add_flag("--quiet,-q", merge.quiet, "Print nothing on success");

  if (refuse_unknown_command(app, argc, argv)) return kExitBadInput;
  try {
    app.parse(argc, argv);
    if (*study_cmd && !*merge_cmd && study.file.empty()) {
      throw CLI::RequiredError("FILE");
    }
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints help, version or the usage error
    return status == 0 ? kExitOk : kExitBadInput;
  }

  if (*run_cmd) return run_command(run);
  if (*paper_cmd) return paper_command(paper);
  if (*plot_cmd) return plot_command(plot);
  if (*scenario_cmd && keys) return (std::cout << rovsmc::scenario_keys_markdown(), kExitOk);
  if (*scenario_cmd) return scenario_command(show);
  if (*check_cmd) return check_command(check);
  if (*merge_cmd) return study_merge_command(merge);
  if (*study_cmd) return study_command(study);
  return kExitBadInput;
}
