// Scenarios: the whole experiment of Section IV -- time grid, plant (Table I), thrusters,
// model error, reference, disturbance, initial values, the position sensor (sensor.hpp) and
// the controllers to compare (Table II) -- as a YAML file. Parsed on top of the paper's values,
// overridden from the command line (--set KEY.PATH=VALUE), validated completely, and written back
// resolved.
//
// scenarios/paper.yaml documents the schema; the same text is compiled into the library as
// the default scenario (default_scenario_yaml()).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {

/// One observer-controller pair of a scenario, under the name its outputs are written as.
struct NamedController {
  std::string name;  ///< [A-Za-z0-9_-]+ (it becomes part of file names)
  ControllerParameters parameters;
  ControllerSampling sampling;  ///< `rate_hz`, `substeps`, `integrator`; continuous when absent
};

/// Everything one comparison needs. A Scenario returned by this module is always valid: every
/// value was range-checked when it was parsed. (A default-constructed Scenario has no
/// controllers and a zero reference; use default_scenario() for the paper's.)
struct Scenario {
  SimulationSettings simulation;
  /// Plant, nominal model, thrusters, reference, disturbance and sensor (validated against
  /// `simulation.step`). `loop.controller` is unused here: each run takes its controller from
  /// `controllers`.
  ClosedLoopParameters loop;
  InitialConditions initial;
  std::vector<NamedController> controllers;  ///< in file order, at least one

  /// The controller called `name`, or nullptr.
  const NamedController* find(std::string_view name) const;
};

/// A scenario that cannot be read, parsed or validated, or a malformed override. The message
/// is complete and meant for the user, e.g.
///   `scenarios/x.yaml:12:14: controllers.antsmc.law.alpha: 2.5 is out of range; allowed: 1
///   (SMC) or 1 < alpha < 2 (...)`
/// or, for a value that came from an override, `--set KEY=VALUE: KEY: ...`.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Limits on a scenario's text, checked before or while it is parsed: a real scenario is a few
/// KiB, five levels deep, a few hundred values.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  ///< a file or a --set
inline constexpr int kMaxScenarioNesting = 32;             ///< levels of lists and maps
inline constexpr std::size_t kMaxScenarioValues = 100000;  ///< YAML nodes, aliases expanded

/// The work one run may ask for, checked with the rest of the scenario so that a mistyped
/// step, log interval or duration is refused before hours of computing or gigabytes of CSV.
struct WorkLimits {
  double max_steps = 1e9;      ///< RK4 steps per controller (about 2 h on one core)
  double max_csv_bytes = 2e9;  ///< estimated size of one controller's CSV [bytes]
  /// No limit but the exactness one (2^53 steps), for a run asked for on purpose.
  static WorkLimits none();
};

/// Bytes a CSV row is taken to have for the estimate: 42 numbers in shortest round-trip form,
/// 846 bytes on average over the paper scenario's 50-s run, rounded up.
inline constexpr double kCsvBytesPerRow = 850.0;

/// Estimated size of one controller's CSV for these settings [bytes].
double estimated_csv_bytes(const SimulationSettings& settings);

/// The paper's scenario (Section IV, Tables I and II) with the controllers antsmc, ntsmc and
/// smc. Equal to parsing scenarios/paper.yaml.
Scenario default_scenario();

/// The text of scenarios/paper.yaml, compiled in: the default scenario, with its comments.
std::string_view default_scenario_yaml();

/// Reads and parses the scenario file at `path`, then applies `overrides` in order (each
/// `KEY.PATH=VALUE`, VALUE a YAML flow value). A file over kMaxScenarioBytes is refused
/// unread, an empty (whitespace-only) file is refused, and a run beyond `limits` is refused like
/// any other bad value. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                       const WorkLimits& limits = {});

/// Parses scenario text; `source_name` (usually the file name) prefixes error locations.
/// Missing keys take the paper's values; a `controllers` map replaces the default set.
/// Throws ScenarioError.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {},
                        const WorkLimits& limits = {});

/// The default scenario with `overrides` applied to its YAML text. Throws ScenarioError.
Scenario default_scenario_with(const std::vector<std::string>& overrides,
                               const WorkLimits& limits = {});

/// A hint for a mistyped name, as the scenario's own messages give it: "; did you mean
/// 'CLOSEST'?" when a candidate is close (small edit distance, case-insensitive, or `name` a
/// prefix of it), else "; allowed: A, B, C"; empty when there are no candidates.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

/// The scenario as YAML with every key explicit and every double in shortest round-trip form:
/// parse_scenario(to_yaml(s), ...) reproduces `s` bit for bit (`loop.controller` excepted).
std::string to_yaml(const Scenario& scenario);

}  // namespace rovsmc
