// What every fuzz target checks of a scenario the parser accepted: it prints and reads back to
// the same text, and a few steps of every controller run without undefined behaviour. Shared
// with tests/test_fuzz_inputs.cpp, which replays the corpus and every past finding.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc::fuzz {

/// Formats every row as the CSV would (the shortest round-trip printing of any double).
class RowText final : public LogSink {
 public:
  void write(const LogRow& row) override {
    text_.clear();
    append_csv_row(text_, row);
  }

 private:
  std::string text_;
};

/// False if the round trip of to_yaml() (scenario.hpp) fails; throws what the library throws.
inline bool check_accepted(const Scenario& scenario) {
  const std::string yaml = to_yaml(scenario);
  const Scenario again = parse_scenario(yaml, "(resolved)", {}, WorkLimits::none());
  if (to_yaml(again) != yaml) return false;

  // 16 steps whatever the scenario's duration (the fuzzer must stay fast), logged each step.
  SimulationSettings settings = scenario.simulation;
  // (A step over 1e307 would make 16 steps overflow: then a single step.)
  settings.duration = std::isfinite(16 * settings.step) ? 16 * settings.step : settings.step;
  settings.log_interval = settings.step;
  settings.settling_time = std::min(settings.settling_time, settings.duration / 2);
  for (const NamedController& c : scenario.controllers) {
    // loop_for: the controller's sampling too, so the sampled kernel is fuzzed with the rest.
    const ClosedLoop loop(scenario.loop_for(c));
    RowText rows;
    (void)simulate(loop, scenario.initial, settings, &rows);
  }
  return true;
}

/// One override per line of `text`, at most 8 (the input format of fuzz_scenario_override).
inline std::vector<std::string> override_lines(const std::string& text) {
  std::vector<std::string> overrides;
  for (std::size_t start = 0; start <= text.size() && overrides.size() < 8;) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    overrides.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return overrides;
}

}  // namespace rovsmc::fuzz
