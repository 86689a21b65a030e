// The study's reports: runs.csv, summary.json, summary.md, the worst runs, shard manifests.
#include "rovsmc/study.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/output_file.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Metric columns.

constexpr std::array<const char*, 4> kDofNames{"x", "y", "z", "psi"};
constexpr std::array<const char*, 4> kVelocityNames{"u", "v", "w", "r"};

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    const auto dof = [&](const std::string& base, const std::array<const char*, 4>& suffix) {
      for (const char* s : suffix) n.push_back(base + "_" + s);
    };
    const auto thr = [&](const std::string& base) {
      for (int j = 1; j <= 5; ++j) n.push_back(base + "_u" + std::to_string(j));
    };
    dof("tracking_rms", kDofNames);
    dof("tracking_max", kDofNames);
    dof("convergence_time", kDofNames);
    dof("observer_convergence_time", kDofNames);
    dof("velocity_estimate_rms", kVelocityNames);
    dof("tau_total_variation", kDofNames);
    thr("thrust_total_variation");
    thr("command_total_variation");
    n.emplace_back("control_energy");
    n.emplace_back("saturation_fraction");
    dof("final_gain", kDofNames);
    dof("final_gamma2", kDofNames);
    return n;
  }();
  return names;
}

std::vector<double> metric_values(const Metrics& m) {
  std::vector<double> v;
  v.reserve(metric_names().size());
  const auto add4 = [&](const Vec4& x) {
    for (int j = 0; j < 4; ++j) v.push_back(x[j]);
  };
  const auto add5 = [&](const Vec5& x) {
    for (int j = 0; j < 5; ++j) v.push_back(x[j]);
  };
  add4(m.tracking_rms);
  add4(m.tracking_max);
  add4(m.convergence_time);
  add4(m.observer_convergence_time);
  add4(m.velocity_estimate_rms);
  add4(m.tau_total_variation);
  add5(m.thrust_total_variation);
  add5(m.command_total_variation);
  v.push_back(m.control_energy);
  v.push_back(m.saturation_fraction);
  add4(m.final_gain);
  add4(m.final_gamma2);
  return v;
}

// Column offsets of the metrics the summary uses.
constexpr std::size_t kTrackingRms = 0;
constexpr std::size_t kTrackingMax = 4;
constexpr std::size_t kVelocityRms = 16;
constexpr std::size_t kTauTv = 20;
constexpr std::size_t kControlEnergy = 34;
constexpr std::size_t kSaturation = 35;

double max4(const std::vector<double>& m, std::size_t offset) {
  return std::max({m[offset], m[offset + 1], m[offset + 2], m[offset + 3]});
}

// The summary's main metrics of one ok row.
struct MainMetric {
  const char* name;
  const char* meaning;
  double (*value)(const std::vector<double>&);
};
const std::array<MainMetric, 6> kMainMetrics{{
    {"tracking_rms", "max over DOF of tracking_rms [m, rad]",
     [](const std::vector<double>& m) { return max4(m, kTrackingRms); }},
    {"tracking_max", "max over DOF of tracking_max [m, rad]",
     [](const std::vector<double>& m) { return max4(m, kTrackingMax); }},
    {"chattering", "max over DOF of tau_total_variation [N/s, N m/s]",
     [](const std::vector<double>& m) { return max4(m, kTauTv); }},
    {"velocity_estimate_rms", "max over DOF of velocity_estimate_rms [m/s, rad/s]",
     [](const std::vector<double>& m) { return max4(m, kVelocityRms); }},
    {"control_energy", "control_energy [N^2 s]",
     [](const std::vector<double>& m) { return m[kControlEnergy]; }},
    {"saturation_fraction", "saturation_fraction",
     [](const std::vector<double>& m) { return m[kSaturation]; }},
}};

bool meets_spec(const StudySpec& spec, const RunRow& row) {
  if (row.status != "ok") return false;
  const auto& m = row.metrics;
  if (spec.tracking_rms_max && !(max4(m, kTrackingRms) <= *spec.tracking_rms_max)) return false;
  if (spec.tracking_max_max && !(max4(m, kTrackingMax) <= *spec.tracking_max_max)) return false;
  if (spec.chattering_max && !(max4(m, kTauTv) <= *spec.chattering_max)) return false;
  if (spec.control_energy_max && !(m[kControlEnergy] <= *spec.control_energy_max)) return false;
  return true;
}

std::string sanitize(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    if (c == '"') c = '\'';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? format_double(v) : "null";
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
  std::array<std::vector<double>, kMainMetrics.size()> values;  // sorted
};

std::vector<ControllerStats> statistics(const Study& study, const std::vector<RunRow>& rows) {
  std::vector<ControllerStats> stats;
  for (const std::string& c : study.controllers) stats.push_back({c, 0, 0, 0, 0, 0, {}});
  for (const RunRow& row : rows) {
    auto it = std::find_if(stats.begin(), stats.end(),
                           [&](const ControllerStats& s) { return s.name == row.controller; });
    if (it == stats.end()) continue;
    ++it->runs;
    if (row.status == "ok") {
      ++it->ok;
      for (std::size_t k = 0; k < kMainMetrics.size(); ++k) {
        it->values[k].push_back(kMainMetrics[k].value(row.metrics));
      }
    } else if (row.status == "diverged") {
      ++it->diverged;
    } else {
      ++it->failed;
    }
    if (meets_spec(study.spec, row)) ++it->successes;
  }
  for (ControllerStats& s : stats) {
    for (auto& v : s.values) std::sort(v.begin(), v.end());
  }
  return stats;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// runs.csv.

std::string runs_csv_header(const Study& study) {
  std::string h = "sample";
  for (const std::string& c : study.value_columns()) h += "," + c;
  h += ",controller,status,reason";
  for (const std::string& m : metric_names()) h += "," + m;
  return h + "\n";
}

std::string runs_csv_row(const Study&, const Sample& sample, const StudyRun& run) {
  std::string row = std::to_string(sample.index);
  for (const std::string& v : sample.values) row += "," + sanitize(v);
  row += "," + run.controller + "," + status_name(run.status) + "," + sanitize(run.reason);
  if (run.status == StudyRun::Status::kOk) {
    for (const double v : metric_values(run.metrics)) {
      row += ',';
      append_double(row, v);
    }
  } else {
    row.append(metric_names().size(), ',');
  }
  return row + "\n";
}

std::vector<RunRow> parse_runs_csv(const Study& study, const std::string& text,
                                   const std::string& source) {
  std::vector<RunRow> rows;
  const std::string header = runs_csv_header(study);
  if (text.compare(0, header.size(), header) != 0) {
    throw StudyError(source + ":1: the header does not match the study's runs.csv header");
  }
  const std::size_t values = study.value_columns().size();
  const std::size_t fields = 1 + values + 3 + metric_names().size();
  std::size_t start = header.size();
  int line_number = 1;
  while (start < text.size()) {
    ++line_number;
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      throw StudyError(source + ":" + std::to_string(line_number) + ": truncated row");
    }
    RunRow row;
    row.line = text.substr(start, end + 1 - start);
    const std::vector<std::string> f = split_csv(text.substr(start, end - start));
    start = end + 1;
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    if (f.size() != fields) {
      throw StudyError(where + std::to_string(f.size()) + " fields; expected " +
                       std::to_string(fields));
    }
    char* stop = nullptr;
    row.sample = std::strtoll(f[0].c_str(), &stop, 10);
    if (f[0].empty() || *stop != '\0' || row.sample < 0) {
      throw StudyError(where + "bad sample index '" + f[0] + "'");
    }
    row.controller = f[1 + values];
    row.status = f[2 + values];
    if (row.status == "ok") {
      for (std::size_t j = 4 + values; j < f.size(); ++j) {
        row.metrics.push_back(std::strtod(f[j].c_str(), nullptr));
      }
    } else if (row.status != "diverged" && row.status != "failed") {
      throw StudyError(where + "bad status '" + row.status + "'");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void sort_rows(const Study& study, std::vector<RunRow>& rows) {
  const auto order = [&](const std::string& c) {
    return std::find(study.controllers.begin(), study.controllers.end(), c) -
           study.controllers.begin();
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const RunRow& a, const RunRow& b) {
    if (a.sample != b.sample) return a.sample < b.sample;
    return order(a.controller) < order(b.controller);
  });
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double position = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

std::string summary_json(const Study& study, const std::vector<RunRow>& rows, bool partial) {
  const std::vector<ControllerStats> stats = statistics(study, rows);
  const std::int64_t total =
      study.total_samples() * static_cast<std::int64_t>(study.controllers.size());
  std::string j = "{\n";
  j += "  \"study\": " + json_string(study.source) + ",\n";
  j += "  \"seed\": " + std::to_string(study.seed) + ",\n";
  j += "  \"samples\": " + std::to_string(study.total_samples()) + ",\n";
  j += std::string("  \"partial\": ") + (partial ? "true" : "false") + ",\n";
  j += "  \"runs_done\": " + std::to_string(rows.size()) + ",\n";
  j += "  \"runs_total\": " + std::to_string(total) + ",\n";
  j += "  \"spec\": {";
  std::string spec;
  const auto add_spec = [&](const char* name, const std::optional<double>& v) {
    if (v) spec += std::string(spec.empty() ? "" : ", ") + "\"" + name + "\": " + json_number(*v);
  };
  add_spec("tracking_rms_max", study.spec.tracking_rms_max);
  add_spec("tracking_max_max", study.spec.tracking_max_max);
  add_spec("chattering_max", study.spec.chattering_max);
  add_spec("control_energy_max", study.spec.control_energy_max);
  j += spec + "},\n";
  j += "  \"sweep\": [";
  for (std::size_t k = 0; k < study.sweep.size(); ++k) {
    j += (k ? ", " : "") + json_string(study.sweep[k].key);
  }
  j += "],\n";
  j += "  \"metrics\": {";
  for (std::size_t k = 0; k < kMainMetrics.size(); ++k) {
    j += std::string(k ? ", " : "") + "\"" + kMainMetrics[k].name +
         "\": " + json_string(kMainMetrics[k].meaning);
  }
  j += "},\n";
  j += "  \"controllers\": {\n";
  for (std::size_t c = 0; c < stats.size(); ++c) {
    const ControllerStats& s = stats[c];
    j += "    " + json_string(s.name) + ": {\n";
    j += "      \"runs\": " + std::to_string(s.runs) + ", \"ok\": " + std::to_string(s.ok) +
         ", \"diverged\": " + std::to_string(s.diverged) +
         ", \"failed\": " + std::to_string(s.failed) + ",\n";
    j += "      \"successes\": " + std::to_string(s.successes) + ", \"success_rate\": " +
         json_number(s.runs ? static_cast<double>(s.successes) / static_cast<double>(s.runs)
                            : std::nan("")) +
         ",\n";
    for (std::size_t k = 0; k < kMainMetrics.size(); ++k) {
      const auto& v = s.values[k];
      j += std::string("      \"") + kMainMetrics[k].name +
           "\": {\"median\": " + json_number(percentile(v, 50)) +
           ", \"p5\": " + json_number(percentile(v, 5)) +
           ", \"p95\": " + json_number(percentile(v, 95)) +
           ", \"min\": " + json_number(v.empty() ? std::nan("") : v.front()) +
           ", \"max\": " + json_number(v.empty() ? std::nan("") : v.back()) + "}" +
           (k + 1 < kMainMetrics.size() ? ",\n" : "\n");
    }
    j += std::string("    }") + (c + 1 < stats.size() ? ",\n" : "\n");
  }
  j += "  }\n}\n";
  return j;
}

std::string summary_md(const Study& study, const std::vector<RunRow>& rows, bool partial) {
  const std::vector<ControllerStats> stats = statistics(study, rows);
  const std::int64_t total =
      study.total_samples() * static_cast<std::int64_t>(study.controllers.size());
  std::string m = "# Study " + study.source + "\n\n";
  if (partial) {
    m += "**PARTIAL: interrupted after " + std::to_string(rows.size()) + " of " +
         std::to_string(total) + " runs.**\n\n";
  }
  m += std::to_string(study.total_samples()) + " samples x " +
       std::to_string(study.controllers.size()) + " controllers, seed " +
       std::to_string(study.seed) + ". Spec:";
  std::string spec;
  const auto add_spec = [&](const char* text, const std::optional<double>& v) {
    if (v) spec += std::string(spec.empty() ? " " : ", ") + text + " <= " + format_double(*v);
  };
  add_spec("max-DOF tracking RMS", study.spec.tracking_rms_max);
  add_spec("max-DOF tracking max", study.spec.tracking_max_max);
  add_spec("max-DOF chattering (tau total variation)", study.spec.chattering_max);
  add_spec("control energy", study.spec.control_energy_max);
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
  for (std::size_t k = 0; k < kMainMetrics.size(); ++k) {
    m += std::string("| ") + kMainMetrics[k].name + " |";
    for (const ControllerStats& s : stats) {
      const auto& v = s.values[k];
      m += " " + short_number(percentile(v, 50)) + " [" + short_number(percentile(v, 5)) + ", " +
           short_number(percentile(v, 95)) + "] |";
    }
    m += "\n";
  }
  m += "\n";
  for (const MainMetric& mm : kMainMetrics)
    m += std::string("- `") + mm.name + "`: " + mm.meaning + "\n";
  return m;
}

std::vector<const RunRow*> worst_runs(const Study& study, const std::vector<RunRow>& rows) {
  std::vector<const RunRow*> ok;
  for (const RunRow& r : rows) {
    if (r.status == "ok") ok.push_back(&r);
  }
  // rows are sorted, so a stable sort on descending RMS breaks ties by sample, then controller.
  std::stable_sort(ok.begin(), ok.end(), [](const RunRow* a, const RunRow* b) {
    return max4(a->metrics, kTrackingRms) > max4(b->metrics, kTrackingRms);
  });
  if (ok.size() > static_cast<std::size_t>(study.keep_worst)) ok.resize(study.keep_worst);
  return ok;
}

void write_study_outputs(const Study& study, const std::vector<RunRow>& rows,
                         const std::string& directory, bool partial) {
  const fs::path dir(directory);
  std::string csv = runs_csv_header(study);
  for (const RunRow& r : rows) csv += r.line;
  const std::string tag = partial ? ".partial" : "";
  write_file_atomically((dir / ("runs" + tag + ".csv")).string(), csv);
  write_file_atomically((dir / ("summary" + tag + ".json")).string(),
                        summary_json(study, rows, partial));
  write_file_atomically((dir / ("summary" + tag + ".md")).string(),
                        summary_md(study, rows, partial));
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
