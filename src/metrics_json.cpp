#include "rovsmc/metrics_json.hpp"

#include "json_documents.hpp"
#include "json_text.hpp"
#include "scenario_fields.hpp"

namespace rovsmc {

namespace {

using detail::Field;
using detail::Json;
using detail::metric_settings_fields;

// The mode in the words of law.update (kPluginUpdates), the same two ways a controller runs.
Json sampling_json(const ControllerSampling& sampling, const SimulationSettings& settings) {
  if (!sampling.sampled()) return {{"mode", name_of(kPluginUpdates, PluginUpdate::continuous)}};
  return {{"mode", name_of(kPluginUpdates, PluginUpdate::sampled)},
          {"rate_hz", sampling.rate_hz},
          {"substeps", sampling.resolved_substeps(settings.step)},
          {"integrator", name(sampling.integrator)}};
}

// The settings the metrics depend on, from the schema's list (their keys and order).
Json settings_json(const SimulationSettings& settings) {
  struct Numbers {
    Json& out;
    void number(const Field& f, double v) { out[std::string(f.key)] = v; }
  };
  Json j = Json::object();
  Numbers numbers{j};
  metric_settings_fields(numbers, settings);
  return j;
}

Json run_json(const RunRecord& run, const SimulationSettings& settings) {
  const SimulationResult& r = run.result;
  Json j;
  j["status"] = r.ok ? "ok" : r.interrupted ? "interrupted" : "diverged";
  j["sampling"] = sampling_json(run.sampling, settings);
  if (!r.ok && !r.interrupted) {
    j["fault"] = {{"time", r.fault.time},
                  {"state", state_name(r.fault.state_index)},
                  {"value", r.fault.value}};
  }
  j["simulated_time"] = r.metrics.duration;
  for (const MetricInfo& metric : metric_list()) {
    if (!metric.reported(r.metrics)) continue;
    j[std::string(metric.name)] = detail::metric_json(metric, r.metrics);
  }
  return j;
}

}  // namespace

namespace detail {

Json metrics_document(const std::vector<RunRecord>& runs, const SimulationSettings& settings,
                      const std::string& scenario_source, std::optional<double> boundary_layer,
                      const ThrusterParameters& thrusters) {
  Json j;
  j["generator"] = "rovsmc";
  j["scenario"] = scenario_source;
  if (!thrusters.layout.empty()) {
    Json list = Json::array();
    for (const ThrusterSpec& t : resolved_layout(thrusters)) {
      list.push_back(
          {{"name", t.name}, {"max_forward", t.max_forward}, {"max_backward", t.max_backward}});
    }
    j["vehicle"] = {{"thrusters", list}};
  }
  if (boundary_layer) j["boundary_layer"] = *boundary_layer;
  j["settings"] = settings_json(settings);
  Json& controllers = j["controllers"] = Json::object();
  for (const RunRecord& run : runs) controllers[run.name] = run_json(run, settings);
  j["metric_schema"] = metric_schema_json(runs.empty() ? Metrics() : runs.front().result.metrics);
  return j;
}

}  // namespace detail

std::string metrics_json(const std::vector<RunRecord>& runs, const SimulationSettings& settings,
                         const std::string& scenario_source, std::optional<double> boundary_layer,
                         const ThrusterParameters& thrusters) {
  return detail::json_text(
      detail::metrics_document(runs, settings, scenario_source, boundary_layer, thrusters));
}

}  // namespace rovsmc
