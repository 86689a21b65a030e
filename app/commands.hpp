// The rovsmc command-line tool's subcommands. Each returns the process exit status:
// 0 success, 1 output error (cannot write, figure script failed), 2 bad input,
// 3 numerical failure of a run, 128 + signal when interrupted (interrupt.hpp).
#pragma once

#include <string>
#include <vector>

namespace rovsmc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitOutputError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumericalFailure = 3;

/// Where the scenario comes from: a file (empty = the embedded paper scenario) and overrides.
struct ScenarioSource {
  std::string file;
  std::vector<std::string> overrides;
  bool force = false;  ///< lift the work limits (steps, CSV size) of WorkLimits
  std::vector<std::string> allowed_plugins;  ///< --allow-plugin PATH (WorkLimits)
};

struct RunOptions {
  ScenarioSource scenario;
  std::vector<std::string> controllers;  ///< empty: every controller of the scenario
  std::string out_dir = "results";
  bool quiet = false;
};

struct PaperOptions {
  ScenarioSource scenario;
  std::string out_dir = "results/paper";
  double boundary_layer = 0.02;  ///< Delta of eq. (65) for the second set of runs
  bool no_plots = false;         ///< data/ and metrics.json only: no figures, no report.md
  bool quiet = false;
};

/// `rovsmc compare`: two or more controllers of one scenario side by side.
struct CompareOptions {
  ScenarioSource scenario;
  /// Each a controller of the scenario or, when it has none of that name, the preset of that
  /// name (added as `--set controllers.NAME.preset=NAME`); at least two, each once.
  std::vector<std::string> controllers;
  std::string out_dir = "results/compare";
  bool no_plots = false;  ///< CSVs and metrics.json only: no figures, no report.md
  bool quiet = false;
};

struct PlotOptions {
  std::string dir;
  bool figures_only = false;
  bool compare = false;  ///< the figures and report.md of `rovsmc compare` (a run output)
  bool quiet = false;
};

/// `rovsmc vehicle`: the scenario's plant and thrusters (vehicle_report.hpp).
struct VehicleOptions {
  ScenarioSource scenario;
  bool json = false;  ///< JSON instead of text
};

int run_command(const RunOptions& options);
int paper_command(const PaperOptions& options);
int compare_command(const CompareOptions& options);
int plot_command(const PlotOptions& options);
int scenario_command(const ScenarioSource& source);
int check_command(const ScenarioSource& source);
int vehicle_command(const VehicleOptions& options);

}  // namespace rovsmc::cli
