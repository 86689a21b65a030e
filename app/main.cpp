// rovsmc: simulate the output-feedback sliding-mode closed loop of Wang, Gu, Gao and Zhu.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

namespace {

void add_scenario_options(CLI::App& command, rovsmc::cli::ScenarioSource& source) {
  command.add_option("--scenario", source.file,
                     "Scenario YAML file (default: the paper's Section IV, built in)");
  command.add_option("--set", source.overrides,
                     "Override one scenario key, KEY.PATH=VALUE (repeatable), for example "
                     "--set controllers.ntsmc.law.alpha=7/5");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rovsmc::cli;
  CLI::App app{
      "rovsmc: output-feedback adaptive terminal sliding-mode control of a 4-DOF ROV\n"
      "(Wang, Gu, Gao, Zhu). Exit status: 0 ok, 1 cannot write output, 2 bad input,\n"
      "3 numerical failure.",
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

  ScenarioSource show;
  CLI::App* scenario_cmd = app.add_subcommand(
      "scenario", "Print the resolved scenario as YAML (reads back with --scenario)");
  add_scenario_options(*scenario_cmd, show);

  ScenarioSource check;
  CLI::App* check_cmd = app.add_subcommand("check", "Validate a scenario file without running it");
  check_cmd->add_option("FILE", check.file, "Scenario YAML file")->required();
  check_cmd->add_option("--set", check.overrides, "Override one scenario key (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints help, version or the usage error
    return status == 0 ? kExitOk : kExitBadInput;
  }

  if (*run_cmd) return run_command(run);
  if (*scenario_cmd) return scenario_command(show);
  if (*check_cmd) return check_command(check);
  return kExitBadInput;
}
