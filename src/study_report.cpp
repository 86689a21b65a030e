// The study's reports from typed runs: summary.json, summary.md, the worst runs, shard manifests.
#include "rovsmc/study.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <system_error>

#include "json_documents.hpp"
#include "json_text.hpp"
#include "rovsmc/output_file.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;
using detail::Json;

// ---------------------------------------------------------------------------------------------
// The summary's main metrics and the spec, named by the metric list.

const MetricInfo& metric_named(std::string_view name) {
  const MetricInfo* metric = find_metric(name);
  assert(metric != nullptr);
  return *metric;
}

// The largest of `values`, the first one when some compare unordered (NaN): as std::max.
double max_over(std::span<const double> values) {
  double largest = values[0];
  for (const double v : values.subspan(1)) {
    if (largest < v) largest = v;
  }
  return largest;
}

// A main metric of the summary: a metric, its maximum over the components when not a scalar.
struct MainMetric {
  const char* name;
  const MetricInfo& metric;
  double value(const Metrics& m) const { return max_over(metric.values(m)); }
  std::string meaning() const {
    const std::string unit = metric.unit.empty() ? "" : " [" + std::string(metric.unit) + "]";
    const std::string over = metric.shape == MetricShape::kScalar ? "" : "max over DOF of ";
    return over + std::string(metric.name) + unit;
  }
};
const std::array<MainMetric, 6>& main_metrics() {
  static const std::array<MainMetric, 6> metrics{{
      {"tracking_rms", metric_named("tracking_rms")},
      {"tracking_max", metric_named("tracking_max")},
      {"chattering", metric_named("tau_total_variation")},
      {"velocity_estimate_rms", metric_named("velocity_estimate_rms")},
      {"control_energy", metric_named("control_energy")},
      {"saturation_fraction", metric_named("saturation_fraction")},
  }};
  return metrics;
}
constexpr std::size_t kMainMetricCount = 6;

bool meets_spec(const StudySpec& spec, const StudyRun& run) {
  if (run.status != StudyRun::Status::kOk) return false;
  for (const SpecThreshold& t : kSpecThresholds) {
    const std::optional<double>& limit = spec.*t.threshold;
    if (limit && !(max_over(metric_named(t.metric).values(run.metrics)) <= *limit)) return false;
  }
  return true;
}

std::string short_number(double v) {
  if (!std::isfinite(v)) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// Per controller, the statistics of the summary.
struct ControllerStats {
  std::string name;
  std::int64_t runs = 0, ok = 0, diverged = 0, failed = 0, successes = 0;
  std::array<std::vector<double>, kMainMetricCount> values;  // sorted
};

std::vector<ControllerStats> statistics(const Study& study, const std::vector<StudyRun>& runs) {
  std::vector<ControllerStats> stats;
  for (const std::string& c : study.controllers) stats.push_back({c, 0, 0, 0, 0, 0, {}});
  for (const StudyRun& run : runs) {
    auto it = std::find_if(stats.begin(), stats.end(),
                           [&](const ControllerStats& s) { return s.name == run.controller; });
    if (it == stats.end() || run.status == StudyRun::Status::kInterrupted) continue;
    ++it->runs;
    if (run.status == StudyRun::Status::kOk) {
      ++it->ok;
      for (std::size_t k = 0; k < kMainMetricCount; ++k) {
        it->values[k].push_back(main_metrics()[k].value(run.metrics));
      }
    } else if (run.status == StudyRun::Status::kDiverged) {
      ++it->diverged;
    } else {
      ++it->failed;
    }
    if (meets_spec(study.spec, run)) ++it->successes;
  }
  for (ControllerStats& s : stats) {
    for (auto& v : s.values) std::sort(v.begin(), v.end());
  }
  return stats;
}

std::int64_t runs_done(const std::vector<StudyRun>& runs) {
  return std::count_if(runs.begin(), runs.end(), [](const StudyRun& r) {
    return r.status != StudyRun::Status::kInterrupted;
  });
}

Json controller_json(const ControllerStats& s) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Json j;
  j["runs"] = s.runs;
  j["ok"] = s.ok;
  j["diverged"] = s.diverged;
  j["failed"] = s.failed;
  j["successes"] = s.successes;
  j["success_rate"] =
      s.runs ? static_cast<double>(s.successes) / static_cast<double>(s.runs) : kNaN;
  for (std::size_t k = 0; k < kMainMetricCount; ++k) {
    const std::vector<double>& v = s.values[k];
    j[main_metrics()[k].name] = {{"median", percentile(v, 50)},
                                 {"p5", percentile(v, 5)},
                                 {"p95", percentile(v, 95)},
                                 {"min", v.empty() ? kNaN : v.front()},
                                 {"max", v.empty() ? kNaN : v.back()}};
  }
  return j;
}

}  // namespace

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double position = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

namespace detail {

Json summary_document(const Study& study, const std::vector<StudyRun>& runs, bool partial) {
  const std::vector<ControllerStats> stats = statistics(study, runs);
  Json j;
  j["study"] = study.source;
  j["seed"] = study.seed;
  j["samples"] = study.total_samples();
  j["partial"] = partial;
  j["runs_done"] = runs_done(runs);
  j["runs_total"] = study.total_samples() * static_cast<std::int64_t>(study.controllers.size());
  Json& spec = j["spec"] = Json::object();
  for (const SpecThreshold& t : kSpecThresholds) {
    if (const std::optional<double>& v = study.spec.*t.threshold) spec[t.key] = *v;
  }
  // The metric each threshold set bounds (its maximum over the components): the figures'
  // spec lines come from here, not from a copy of kSpecThresholds.
  Json& spec_metrics = j["spec_metrics"] = Json::object();
  for (const SpecThreshold& t : kSpecThresholds) {
    if (study.spec.*t.threshold) spec_metrics[t.key] = t.metric;
  }
  Json& sweep = j["sweep"] = Json::array();
  for (const SweepKey& k : study.sweep) sweep.push_back(k.key);
  Json& metrics = j["metrics"] = Json::object();
  for (const MainMetric& m : main_metrics()) metrics[m.name] = m.meaning();
  Json& controllers = j["controllers"] = Json::object();
  for (const ControllerStats& s : stats) controllers[s.name] = controller_json(s);
  j["metric_schema"] = metric_schema_json(metrics_shape(study));
  return j;
}

Json thrusters_document(const Study& study) {
  const auto names = [](const std::vector<std::string>& thrusters) {
    Json list = Json::array();
    for (const std::string& t : thrusters) list.push_back(t);
    return list;
  };
  Json j;
  j["study"] = study.source;
  j["thruster_columns"] = study.thruster_columns();
  j["base"] =
      names(study.layouts.empty() ? std::vector<std::string>() : study.layouts[0].thrusters);
  Json& values = j["values"] = Json::array();
  for (std::size_t i = 1; i < study.layouts.size(); ++i) {
    const StudyLayout& l = study.layouts[i];
    values.push_back({{"key", l.key}, {"value", l.value}, {"thrusters", names(l.thrusters)}});
  }
  return j;
}

}  // namespace detail

std::string summary_json(const Study& study, const std::vector<StudyRun>& runs, bool partial) {
  return detail::json_text(detail::summary_document(study, runs, partial));
}

std::string thrusters_json(const Study& study) {
  return detail::json_text(detail::thrusters_document(study));
}

std::string summary_md(const Study& study, const std::vector<StudyRun>& runs, bool partial) {
  const std::vector<ControllerStats> stats = statistics(study, runs);
  const std::int64_t total =
      study.total_samples() * static_cast<std::int64_t>(study.controllers.size());
  std::string m = "# Study " + study.source + "\n\n";
  if (partial) {
    m += "**PARTIAL: interrupted after " + std::to_string(runs_done(runs)) + " of " +
         std::to_string(total) + " runs.**\n\n";
  }
  m += std::to_string(study.total_samples()) + " samples x " +
       std::to_string(study.controllers.size()) + " controllers, seed " +
       std::to_string(study.seed) + ". Spec:";
  std::string spec;
  for (const SpecThreshold& t : kSpecThresholds) {
    if (const std::optional<double>& v = study.spec.*t.threshold) {
      spec += std::string(spec.empty() ? " " : ", ") + t.text + " <= " + format_double(*v);
    }
  }
  m += (spec.empty() ? std::string(" none (success = status ok)") : spec) + ".\n\n";
  m += "| controller | runs | ok | diverged | failed | success rate |\n|---|---|---|---|---|---|\n";
  for (const ControllerStats& s : stats) {
    char rate[32];
    std::snprintf(
        rate, sizeof rate, "%.1f %%",
        s.runs ? 100.0 * static_cast<double>(s.successes) / static_cast<double>(s.runs) : 0.0);
    m += "| " + s.name + " | " + std::to_string(s.runs) + " | " + std::to_string(s.ok) + " | " +
         std::to_string(s.diverged) + " | " + std::to_string(s.failed) + " | " + rate + " |\n";
  }
  m += "\nMedian [5th, 95th percentile] over the ok runs:\n\n| metric |";
  for (const ControllerStats& s : stats) m += " " + s.name + " |";
  m += "\n|---|";
  for (std::size_t c = 0; c < stats.size(); ++c) m += "---|";
  m += "\n";
  for (std::size_t k = 0; k < kMainMetricCount; ++k) {
    m += std::string("| ") + main_metrics()[k].name + " |";
    for (const ControllerStats& s : stats) {
      const auto& v = s.values[k];
      m += " " + short_number(percentile(v, 50)) + " [" + short_number(percentile(v, 5)) + ", " +
           short_number(percentile(v, 95)) + "] |";
    }
    m += "\n";
  }
  m += "\n";
  for (const MainMetric& mm : main_metrics()) {
    m += std::string("- `") + mm.name + "`: " + mm.meaning() + "\n";
  }
  return m;
}

std::vector<const StudyRun*> worst_runs(const Study& study, const std::vector<StudyRun>& runs) {
  std::vector<const StudyRun*> ok;
  for (const StudyRun& r : runs) {
    if (r.status == StudyRun::Status::kOk) ok.push_back(&r);
  }
  // runs are sorted, so a stable sort on descending RMS breaks ties by sample, then controller.
  const MainMetric& rms = main_metrics()[0];
  std::stable_sort(ok.begin(), ok.end(), [&](const StudyRun* a, const StudyRun* b) {
    return rms.value(a->metrics) > rms.value(b->metrics);
  });
  if (ok.size() > static_cast<std::size_t>(study.keep_worst)) ok.resize(study.keep_worst);
  return ok;
}

void write_study_outputs(const Study& study, const std::vector<StudyRun>& runs,
                         const std::string& directory, bool partial) {
  const fs::path dir(directory);
  const std::string tag = partial ? ".partial" : "";
  write_file_atomically((dir / ("runs" + tag + ".csv")).string(), runs_csv(study, runs));
  write_file_atomically((dir / ("summary" + tag + ".json")).string(),
                        summary_json(study, runs, partial));
  write_file_atomically((dir / ("summary" + tag + ".md")).string(),
                        summary_md(study, runs, partial));
  write_file_atomically((dir / "thrusters.json").string(), thrusters_json(study));
  const std::string other = partial ? "" : ".partial";
  std::error_code ec;
  for (const char* name : {"runs", "summary"}) {
    for (const char* ext : {".csv", ".json", ".md"}) {
      if (std::string(name) == "runs" && std::string(ext) != ".csv") continue;
      if (std::string(name) == "summary" && std::string(ext) == ".csv") continue;
      fs::remove(dir / (std::string(name) + other + ext), ec);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Shard manifests.

std::string shard_manifest(const Study& study, const std::string& directory, int shard,
                           int shards) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "rovsmc_study_shard" << YAML::Value << 1;
  out << YAML::Key << "shard" << YAML::Value << shard;
  out << YAML::Key << "shards" << YAML::Value << shards;
  out << YAML::Key << "samples" << YAML::Value << study.samples;
  out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << study.source;
  out << YAML::Key << "directory" << YAML::Value << YAML::DoubleQuoted << directory;
  out << YAML::Key << "text" << YAML::Value << YAML::DoubleQuoted << study.text;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

ShardInfo parse_shard_manifest(const std::string& text, const std::string& source) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || !root["rovsmc_study_shard"] || !root["shard"] || !root["shards"] ||
        !root["samples"] || !root["source"] || !root["directory"] || !root["text"]) {
      throw StudyError(source + ": not a rovsmc study shard manifest");
    }
    ShardInfo info;
    info.shard = root["shard"].as<int>();
    info.shards = root["shards"].as<int>();
    info.samples = root["samples"].as<std::int64_t>();
    info.source = root["source"].as<std::string>();
    info.directory = root["directory"].as<std::string>();
    info.text = root["text"].as<std::string>();
    if (info.shards < 1 || info.shard < 1 || info.shard > info.shards) {
      throw StudyError(source + ": bad shard " + std::to_string(info.shard) + "/" +
                       std::to_string(info.shards));
    }
    return info;
  } catch (const YAML::Exception& e) {
    throw StudyError(source + ": " + e.what());
  }
}

}  // namespace rovsmc
