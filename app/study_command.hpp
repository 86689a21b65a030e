// `rovsmc study`: Monte Carlo and sweep studies on every core, across shards or MPI ranks.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace rovsmc::cli {

struct StudyOptions {
  /// `samples` when --samples is not given: the study file's count.
  static constexpr long long kSamplesOfTheFile = std::numeric_limits<long long>::min();
  std::string file;
  long long samples = kSamplesOfTheFile;  ///< kStudySamples's range (study.hpp)
  int threads = 0;  ///< 0: every hardware thread; clamped to the hardware threads and samples
  std::string out_dir = "results/study";
  std::string shard;  ///< "I/N", empty for all samples
  bool quiet = false;
  bool no_plots = false;
  std::vector<std::string> allowed_plugins;  ///< --allow-plugin PATH (WorkLimits)
};

struct StudyMergeOptions {
  std::string out_dir;                  ///< --out; empty: the first of `shard_dirs` is it
  std::vector<std::string> shard_dirs;  ///< the positionals
  bool quiet = false;
  bool no_plots = false;
  std::vector<std::string> allowed_plugins;  ///< --allow-plugin PATH (WorkLimits)
};

/// Exit status: 0 done (diverged or failed samples are results, not errors), 1 output error,
/// 2 bad input, 130 interrupted (partial outputs written).
int study_command(const StudyOptions& options);
int study_merge_command(const StudyMergeOptions& options);

}  // namespace rovsmc::cli
