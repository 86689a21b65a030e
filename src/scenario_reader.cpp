// The scenario reader: a tree (scenario_tree.hpp) read on top of the default scenario through
// the field lists (scenario_fields.hpp), every value checked as it is read and the relations
// between values at the end (scenario_relations.cpp). This file assembles the scenario and holds
// the entry points; the vehicle blocks are read in scenario_read_vehicle.cpp, the controllers in
// scenario_read_controllers.cpp (scenario_reader.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_files.hpp"
#include "scenario_reader.hpp"
#include "scenario_tree.hpp"

namespace rovsmc {

Scenario detail::Reader::scenario(const Tree& root) {
  Scenario s = default_scenario();
  check_keys(root, "", keys_of([&](auto& a) { fields(a, s); }));
  FieldReader top(*this, root, "", "", nullptr);
  fields(top, s);
  check_relations(s);
  return s;
}

Scenario detail::read_scenario(const Tree& root, std::string_view source,
                               const WorkLimits& limits) {
  return read_resolved(root, source, limits).scenario;
}

detail::ResolvedScenario detail::read_resolved(const Tree& root, std::string_view source,
                                               const WorkLimits& limits) {
  Reader reader(source, limits);
  ResolvedScenario r{
      reader.scenario(root), std::move(reader.origins), std::string(source), limits, {}};
  r.scenario.warnings = sanity_warnings(r.scenario, root, source);
  return r;
}

void detail::check_relations(const ResolvedScenario& resolved) {
  Reader reader(resolved.source, resolved.limits);
  reader.origins = resolved.origins;
  reader.check_relations(resolved.scenario);
}

const NamedController* Scenario::find(std::string_view name) const {
  for (const NamedController& c : controllers) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

ClosedLoopParameters Scenario::loop_for(const NamedController& c) const {
  ClosedLoopParameters parameters = loop;
  parameters.controller = c.parameters;
  parameters.sampling = c.sampling;
  parameters.current.horizon = simulation.duration;  // the current's knots cover the run
  return parameters;
}

Scenario default_scenario() {
  Scenario s;  // the parameter structs' defaults are Table I and Section IV's
  for (const PresetId id : kPaperPresets) s.controllers.push_back({name(id), preset(id), {}});
  return s;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return "";
  const std::vector<std::string_view> views(candidates.begin(), candidates.end());
  return detail::suggestion(name, views);
}

WorkLimits WorkLimits::none() {
  return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), {}};
}

double estimated_csv_bytes(const SimulationSettings& s) {
  const double rows = std::floor(std::round(s.duration / s.step) /
                                 std::max(1.0, std::round(s.log_interval / s.step))) +
                      1.0;
  return static_cast<double>(CsvColumns{}.header().size() + 1) + rows * kCsvBytesPerRow;
}

}  // namespace rovsmc
