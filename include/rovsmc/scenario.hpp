// Scenarios: the whole experiment of Section IV -- time grid, plant (Table I), thrusters,
// model error, reference, disturbance, initial values, the position sensor (sensor.hpp) and
// the controllers to compare (Table II) -- as a YAML file. Parsed on top of the paper's values,
// overridden from the command line (--set KEY.PATH=VALUE), validated completely, and written back
// resolved.
//
// scenarios/paper.yaml lists every key with its default and is compiled into the library at
// build time as the default scenario (default_scenario_yaml()); docs/scenario-keys.md
// (scenario_keys_markdown(), `rovsmc scenario --keys`) gives every key's unit and allowed range.
// Each parameter struct's keys, units and ranges are declared once, in src/scenario_fields.hpp,
// which drives the reader, the writer, the kernel's validate() and that table.
#pragma once

#include <cstddef>
#include <memory>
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

/// A value the scenario allows but that is physically suspect (a weight far from m g, a
/// positive added mass, a nominal model whose net buoyancy is far from the plant's): the run
/// goes on, the CLI prints it on stderr. The library never prints it.
struct ScenarioWarning {
  std::string location;  ///< "file:line:column", "--set KEY=VALUE" or the source name
  std::string key;       ///< "vehicle.weight"
  std::string problem;   ///< what is suspect, with the numbers and the rule
  /// "LOCATION: KEY: PROBLEM".
  std::string text() const { return location + ": " + key + ": " + problem; }
};

/// Everything one comparison needs. A Scenario returned by this module is always valid: every
/// value was range-checked when it was parsed. (A default-constructed Scenario has no
/// controllers and a zero reference; use default_scenario() for the paper's.)
struct Scenario {
  SimulationSettings simulation;
  /// Plant, nominal model, thrusters, reference, disturbance and sensor (validated against
  /// `simulation.step`). Its `controller` and `sampling` are not the scenario's: a run takes
  /// them from one of `controllers`, through loop_for().
  ClosedLoopParameters loop;
  InitialConditions initial;
  std::vector<NamedController> controllers;  ///< in file order, at least one
  /// The physical sanity warnings of the values as loaded (sanity rules: docs/vehicles.md,
  /// "Sanity warnings"), in key order. Not a value of the scenario: to_yaml() does not write it.
  std::vector<ScenarioWarning> warnings;

  /// The controller called `name`, or nullptr.
  const NamedController* find(std::string_view name) const;

  /// The closed loop of one run: `loop` with the parameters and sampling of `controller`
  /// (usually one of `controllers`). The one way to build a run from a scenario.
  ClosedLoopParameters loop_for(const NamedController& controller) const;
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

/// A thruster layout whose B lacks rank 4, every thruster valid by itself: the scenario is
/// refused with what(), and `thrusters` is the layout as read, for a report of B, its singular
/// values and the directions no thrust reaches (`rovsmc vehicle`, unactuated_layout_text()).
class UnactuatedLayoutError : public ScenarioError {
 public:
  UnactuatedLayoutError(const std::string& message, const ThrusterParameters& layout)
      : ScenarioError(message), thrusters(std::make_shared<const ThrusterParameters>(layout)) {}
  /// On the heap: an exception object is only 16-byte aligned, and ThrusterParameters holds
  /// Eigen vectors that AVX builds align to 32 bytes.
  std::shared_ptr<const ThrusterParameters> thrusters;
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
  /// The plugin libraries the command line allows (--allow-plugin PATH; docs/plugins.md): a
  /// scenario that names another is refused, since loading a plugin runs its code and scenario
  /// files travel between people. Compared as canonical paths.
  std::vector<std::string> allowed_plugins;
  /// Whether the caller supplies the laws of law.type external (Python's controller=); the
  /// command line does not, and a scenario with one is refused when read.
  bool external_laws = false;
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

/// The built-in vehicles a scenario can name (`vehicle: NAME`, `nominal_vehicle: NAME`,
/// `--set vehicle=NAME`): "polaris" (the paper's, Table I and eq. 7) and "bluerov2_heavy".
std::vector<std::string> builtin_vehicle_names();

/// The vehicle file vehicles/NAME.yaml of a built-in vehicle, compiled in; empty for another
/// name. A vehicle file is a map of the two sections `vehicle` and `thrusters`, with the keys
/// of a scenario's sections of the same names, every one given (saturate excepted).
std::string_view builtin_vehicle_yaml(std::string_view name);

/// Reads and parses the scenario file at `path`, then applies `overrides` in order (each
/// `KEY.PATH=VALUE`, VALUE a YAML flow value; a layout's thruster is named by its name:
/// `thrusters.layout.NAME.max_forward=2`).
///
/// `vehicle: NAME_OR_PATH` in place of the vehicle map selects a vehicle file (a built-in name,
/// or a path, with a '/' or ending in .yaml, relative to the scenario file's directory): its
/// `vehicle` and `thrusters` sections replace the scenario's, then the keys of the scenario's
/// own `thrusters` map apply on top, then the overrides. `nominal_vehicle: NAME_OR_PATH` is the
/// file's `vehicle` section (its thrusters are not the nominal model's). An override
/// `vehicle=NAME_OR_PATH` (a path relative to the working directory) does the same at once,
/// so that the overrides after it edit that vehicle. A file over kMaxScenarioBytes is refused
/// unread, an empty (whitespace-only) file is refused, and a run beyond `limits` is refused like
/// any other bad value. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                       const WorkLimits& limits = {});

/// Parses scenario text; `source_name` (usually the file name) prefixes error locations, and
/// its directory is where a relative vehicle file path starts.
/// Missing keys take the paper's values; a `controllers` map replaces the default set.
/// Throws ScenarioError.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {},
                        const WorkLimits& limits = {});

/// parse_scenario with relative vehicle file paths starting at `directory` ("": the working
/// directory) instead of source_name's: for text that is not a file (Python's
/// load_scenario(text=...)). Throws ScenarioError.
Scenario parse_scenario_in(const std::string& yaml_text, const std::string& source_name,
                           const std::string& directory,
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
/// parse_scenario(to_yaml(s), ...) reproduces `s` bit for bit (`loop.controller` and
/// `loop.sampling` excepted: they are not the scenario's).
std::string to_yaml(const Scenario& scenario);

/// docs/scenario-keys.md: a Markdown table of every scenario key with its unit, default and
/// allowed range, generated from the same field lists as the reader and the writer.
std::string scenario_keys_markdown();

}  // namespace rovsmc
