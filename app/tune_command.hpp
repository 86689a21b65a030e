// `rovsmc tune`: a controller's gains tuned against a specification over model error
// (docs/tuning.md).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace rovsmc::cli {

struct TuneCommandOptions {
  std::string file;
  int threads = 0;  ///< 0: every hardware thread (at most one per sample)
  std::string out_dir = "results/tune";
  /// `max_evaluations` when --max-evaluations is not given: the file's optimizer.max_evaluations.
  static constexpr long long kEvaluationsOfTheFile = std::numeric_limits<long long>::min();
  long long max_evaluations = kEvaluationsOfTheFile;  ///< N >= 1
  bool quiet = false;
  bool no_plots = false;
  bool keys = false;  ///< print the tuning file's keys (docs/tuning.md) instead
  std::vector<std::string> allowed_plugins;  ///< --allow-plugin PATH (WorkLimits)
};

/// Exit status: 0 done, 1 output error, 2 bad input, 130/143 interrupted (the best so far in
/// tuned.partial.yaml and the other .partial outputs).
int tune_command(const TuneCommandOptions& options);

}  // namespace rovsmc::cli
