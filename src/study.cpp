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
// Messages.

std::string location(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& path,
                       const std::string& message) {
  throw StudyError(location(source, node.Mark()) + ": " + (path.empty() ? "" : path + ": ") +
                   message);
}

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw StudyError(std::string("cannot read ") + what + " '" + path +
                     "': " + std::generic_category().message(errno));
  }
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A number, finite; fractions a/b allowed as in scenarios.
bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  const std::size_t slash = text.find('/');
  if (slash != std::string::npos) {
    double a = 0.0, b = 0.0;
    if (!parse_number(text.substr(0, slash), a) || !parse_number(text.substr(slash + 1), b) ||
        b == 0.0) {
      return false;
    }
    out = a / b;
    return std::isfinite(out);
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(out);
}

double number(const std::string& source, const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!node.IsScalar() || !parse_number(node.Scalar(), value)) {
    fail(source, node, path,
         "'" + (node.IsScalar() ? node.Scalar() : std::string("(not a scalar)")) +
             "' is not a number; allowed: a finite number or a fraction a/b");
  }
  return value;
}

void check_keys(const std::string& source, const YAML::Node& map, const std::string& path,
                const std::vector<std::string>& allowed) {
  for (const auto& entry : map) {
    const std::string name = entry.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      fail(source, entry.first, path.empty() ? name : path + "." + name,
           "unknown key" + did_you_mean(name, allowed));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The resolved base scenario as a YAML tree, to look up base values and check key paths.

// The node at dotted `key` in `root`; on failure sets `why` (and returns a null node).
YAML::Node lookup(const YAML::Node& root, const std::string& key, std::string& why) {
  YAML::Node node;
  node.reset(root);
  std::string walked;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node.IsMap()) {
      why = "'" + walked + "' has no sub-keys";
      return YAML::Node();
    }
    std::vector<std::string> names;
    for (const auto& e : node) names.push_back(e.first.as<std::string>());
    if (std::find(names.begin(), names.end(), part) == names.end()) {
      why = "no scenario key '" + (walked.empty() ? part : walked + "." + part) + "'" +
            did_you_mean(part, names);
      return YAML::Node();
    }
    const YAML::Node child = node[part];
    node.reset(child);
    walked += (walked.empty() ? "" : ".") + part;
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

// The base value of a numeric key: one number or four (per DOF).
bool base_values(const YAML::Node& node, std::vector<double>& out) {
  out.clear();
  double v = 0.0;
  if (node.IsScalar()) {
    if (!parse_number(node.Scalar(), v)) return false;
    out.push_back(v);
    return true;
  }
  if (node.IsSequence() && node.size() == 4) {
    for (const auto& e : node) {
      if (!e.IsScalar() || !parse_number(e.Scalar(), v)) return false;
      out.push_back(v);
    }
    return true;
  }
  return false;
}

std::string list_text(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (j > 0) s += ",";
    s += format_double(values[j]);
  }
  return s + "]";
}

Scenario resolve(const Study& study, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = study.set;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return study.base_file.empty() ? default_scenario_with(overrides)
                                 : parse_scenario(study.base_text, study.base_file, overrides);
}

// Standard normal CDF, for checking that normal bounds have a usable probability.
double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}

Distribution::Kind kind_of(const std::string& name) {
  if (name == "uniform") return Distribution::Kind::kUniform;
  if (name == "normal") return Distribution::Kind::kNormal;
  if (name == "choice") return Distribution::Kind::kChoice;
  if (name == "scale_uniform") return Distribution::Kind::kScaleUniform;
  return Distribution::Kind::kScaleNormal;
}

bool is_scale(Distribution::Kind k) {
  return k == Distribution::Kind::kScaleUniform || k == Distribution::Kind::kScaleNormal;
}

Distribution parse_distribution(const std::string& source, const YAML::Node& spec,
                                const std::string& path, const std::string& name) {
  Distribution d;
  d.kind = kind_of(name);
  const YAML::Node& v = spec[name];
  const std::string at = path + "." + name;
  switch (d.kind) {
    case Distribution::Kind::kUniform:
    case Distribution::Kind::kScaleUniform:
      if (!v.IsSequence() || v.size() != 2) fail(source, v, at, "allowed: [lo, hi]");
      d.lo = number(source, v[0], at + "[0]");
      d.hi = number(source, v[1], at + "[1]");
      if (!(d.lo <= d.hi)) {
        fail(source, v, at,
             "lo = " + format_double(d.lo) + " > hi = " + format_double(d.hi) +
                 "; allowed: lo <= hi");
      }
      break;
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kScaleNormal: {
      if (!v.IsMap()) fail(source, v, at, "allowed: {mean: M, std: S, min: A, max: B}");
      check_keys(source, v, at, {"mean", "std", "min", "max"});
      if (!v["mean"] || !v["std"]) fail(source, v, at, "mean and std are required");
      d.mean = number(source, v["mean"], at + ".mean");
      d.std = number(source, v["std"], at + ".std");
      if (!(d.std > 0.0)) {
        fail(source, v["std"], at + ".std",
             format_double(d.std) + " is out of range; allowed: std > 0");
      }
      if (v["min"]) d.min = number(source, v["min"], at + ".min");
      if (v["max"]) d.max = number(source, v["max"], at + ".max");
      if (!(d.min < d.max)) fail(source, v, at, "min must be < max");
      const double mass =
          normal_cdf((d.max - d.mean) / d.std) - normal_cdf((d.min - d.mean) / d.std);
      if (!(mass >= 0.01)) {
        fail(source, v, at,
             "[min, max] holds too little of the normal's probability (" + format_double(mass) +
                 "); allowed: at least 0.01");
      }
      break;
    }
    case Distribution::Kind::kChoice:
      if (!v.IsSequence() || v.size() == 0) fail(source, v, at, "allowed: a non-empty list");
      for (const auto& c : v) {
        if (!c.IsScalar()) fail(source, c, at, "each choice must be a scalar");
        d.choices.push_back(c.Scalar());
      }
      break;
  }
  return d;
}

// The sweep values of one key.
std::vector<std::string> parse_sweep_values(const std::string& source, const YAML::Node& spec,
                                            const std::string& path) {
  if (!spec.IsMap() || spec.size() != 1 || (!spec["values"] && !spec["linspace"])) {
    fail(source, spec, path, "allowed: {values: [a, b, ...]} or {linspace: [lo, hi, n]}");
  }
  std::vector<std::string> values;
  if (const YAML::Node v = spec["values"]) {
    if (!v.IsSequence() || v.size() == 0) fail(source, v, path + ".values", "a non-empty list");
    for (const auto& e : v) {
      if (!e.IsScalar()) fail(source, e, path + ".values", "each value must be a scalar");
      values.push_back(e.Scalar());
    }
    return values;
  }
  const YAML::Node v = spec["linspace"];
  const std::string at = path + ".linspace";
  if (!v.IsSequence() || v.size() != 3) fail(source, v, at, "allowed: [lo, hi, n]");
  const double lo = number(source, v[0], at + "[0]");
  const double hi = number(source, v[1], at + "[1]");
  const double n = number(source, v[2], at + "[2]");
  if (!(n >= 2 && n <= 10000 && n == std::floor(n))) {
    fail(source, v[2], at + "[2]",
         format_double(n) + " is out of range; allowed: integer 2..10000");
  }
  const auto count = static_cast<int>(n);
  for (int j = 0; j < count; ++j) {
    // Endpoints exact; interior points lo + (hi - lo) j / (n - 1) rounded to 15 significant
    // digits, so that linspace [0.6, 1.4, 5] gives 0.8, not 0.7999999999999999.
    const double x = j == count - 1 ? hi : lo + (hi - lo) * j / (count - 1);
    char text[32];
    std::snprintf(text, sizeof text, "%.15g", x);
    values.push_back(format_double(std::strtod(text, nullptr)));
  }
  return values;
}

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
// Draws (the generator is in random.hpp).

double draw(const Distribution& d, std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
            std::uint64_t stream) {
  const std::uint64_t base = stream << 40;
  switch (d.kind) {
    case Distribution::Kind::kUniform:
    case Distribution::Kind::kScaleUniform: {
      const double u = counter_uniform(seed, sample, key, base);
      return d.lo + (d.hi - d.lo) * u;
    }
    case Distribution::Kind::kChoice: {
      const double u = counter_uniform(seed, sample, key, base);
      const auto n = d.choices.size();
      return static_cast<double>(
          std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1));
    }
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kScaleNormal:
      // Box-Muller, cosine branch only, one pair of counter values per attempt.
      for (std::uint64_t attempt = 0; attempt < (1u << 20); ++attempt) {
        const double z = counter_normal(seed, sample, key, base + 2 * attempt);
        const double x = d.mean + d.std * z;
        if (x >= d.min && x <= d.max) return x;
      }
      throw StudyError("normal draw: no value in [min, max] after 2^20 attempts");
  }
  return 0.0;
}

// ---------------------------------------------------------------------------------------------
// Study.

std::int64_t Study::grid_size() const {
  std::int64_t n = 1;
  for (const SweepKey& s : sweep) n *= static_cast<std::int64_t>(s.values.size());
  return n;
}

std::int64_t Study::total_samples() const {
  return samples * grid_size();
}

std::vector<std::string> Study::value_columns() const {
  std::vector<std::string> columns;
  for (const SweepKey& s : sweep) columns.push_back(s.key);
  for (const VaryKey& v : vary) {
    const std::string name = is_scale(v.distribution.kind) ? v.key + "_scale" : v.key;
    if (v.per_dof) {
      for (const char* d : kDofNames) columns.push_back(name + "_" + d);
    } else {
      columns.push_back(name);
    }
  }
  return columns;
}

Study parse_study(const std::string& text, const std::string& source_name,
                  const std::string& directory) {
  Study study;
  study.source = source_name;
  study.text = text;
  const std::string& src = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw StudyError(location(src, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) fail(src, root, "", "a study file is a map; see docs/studies.md");
  check_keys(
      src, root, "",
      {"base", "set", "controllers", "samples", "seed", "vary", "sweep", "spec", "keep_worst"});

  if (const YAML::Node b = root["base"]) {
    if (!b.IsScalar()) fail(src, b, "base", "allowed: a scenario file path");
    fs::path p(b.Scalar());
    if (p.is_relative()) p = fs::path(directory) / p;
    study.base_file = p.lexically_normal().string();
    try {
      study.base_text = read_text(study.base_file, "base scenario");
    } catch (const StudyError& e) {
      fail(src, b, "base", e.what());
    }
  }
  if (const YAML::Node s = root["set"]) {
    if (!s.IsSequence()) fail(src, s, "set", "allowed: a list of KEY.PATH=VALUE strings");
    for (const auto& e : s) {
      if (!e.IsScalar() || e.Scalar().find('=') == std::string::npos) {
        fail(src, e, "set", "allowed: KEY.PATH=VALUE");
      }
      study.set.push_back(e.Scalar());
    }
  }
  try {
    study.base = resolve(study, {});
  } catch (const ScenarioError& e) {
    fail(src,
         root["set"]    ? root["set"]
         : root["base"] ? root["base"]
                        : root,
         "", std::string("base scenario: ") + e.what());
  }

  std::vector<std::string> known;
  for (const NamedController& c : study.base.controllers) known.push_back(c.name);
  if (const YAML::Node c = root["controllers"]) {
    if (!c.IsSequence() || c.size() == 0) {
      fail(src, c, "controllers", "allowed: a non-empty list of the base scenario's controllers");
    }
    for (const auto& e : c) {
      const std::string name = e.IsScalar() ? e.Scalar() : std::string();
      if (study.base.find(name) == nullptr) {
        fail(src, e, "controllers",
             "'" + name + "' is not a controller of the base scenario" + did_you_mean(name, known));
      }
      if (std::find(study.controllers.begin(), study.controllers.end(), name) !=
          study.controllers.end()) {
        fail(src, e, "controllers", "'" + name + "' is listed twice");
      }
      study.controllers.push_back(name);
    }
  } else {
    study.controllers = known;
  }

  const auto integer = [&](const char* key, double lo, double hi) -> std::optional<double> {
    const YAML::Node n = root[key];
    if (!n) return std::nullopt;
    const double v = number(src, n, key);
    if (!(v >= lo && v <= hi && v == std::floor(v))) {
      fail(src, n, key,
           format_double(v) + " is out of range; allowed: an integer " + format_double(lo) + ".." +
               format_double(hi));
    }
    return v;
  };
  if (const auto v = integer("seed", 0, 9007199254740992.0)) {
    study.seed = static_cast<std::uint64_t>(*v);
  }
  if (const auto v = integer("keep_worst", 0, 1000)) study.keep_worst = static_cast<int>(*v);

  YAML::Node resolved;
  try {
    resolved = YAML::Load(to_yaml(study.base));
  } catch (const YAML::Exception& e) {
    throw StudyError(src + ": internal error reading the resolved base scenario: " + e.msg);
  }
  // Checks that KEY=VALUE applies to the base scenario.
  const auto check_override = [&](const YAML::Node& at, const std::string& path,
                                  const std::string& key, const std::string& value) {
    try {
      (void)resolve(study, {key + "=" + value});
    } catch (const ScenarioError& e) {
      fail(src, at, path, std::string("the value ") + value + " does not apply: " + e.what());
    }
  };
  const auto check_key = [&](const YAML::Node& at, const std::string& path,
                             const std::string& key) {
    std::string why;
    const YAML::Node node = lookup(resolved, key, why);
    if (!why.empty()) fail(src, at, path, why);
    return node;
  };

  if (const YAML::Node sw = root["sweep"]) {
    if (!sw.IsMap() || sw.size() == 0 || sw.size() > 2) {
      fail(src, sw, "sweep",
           "allowed: a map of one or two scenario keys to {values} or {linspace}");
    }
    for (const auto& e : sw) {
      const std::string key = e.first.as<std::string>();
      const std::string path = "sweep." + key;
      check_key(e.first, path, key);
      SweepKey s{key, parse_sweep_values(src, e.second, path)};
      for (const std::string& value : s.values) check_override(e.second, path, key, value);
      study.sweep.push_back(std::move(s));
    }
  }

  if (const YAML::Node va = root["vary"]) {
    if (!va.IsMap()) fail(src, va, "vary", "allowed: a map of scenario keys to distributions");
    for (const auto& e : va) {
      const std::string key = e.first.as<std::string>();
      const std::string path = "vary." + key;
      for (const SweepKey& s : study.sweep) {
        if (s.key == key) fail(src, e.first, path, "is also swept; vary or sweep a key, not both");
      }
      const YAML::Node base_node = check_key(e.first, path, key);
      const YAML::Node& spec = e.second;
      const std::vector<std::string> kinds{"uniform", "normal", "choice", "scale_uniform",
                                           "scale_normal"};
      if (!spec.IsMap()) {
        fail(src, spec, path, "allowed: {uniform|normal|choice|scale_uniform|scale_normal: ...}");
      }
      std::vector<std::string> allowed = kinds;
      allowed.emplace_back("per_dof");
      check_keys(src, spec, path, allowed);
      std::string kind;
      for (const std::string& k : kinds) {
        if (spec[k]) {
          if (!kind.empty())
            fail(src, spec, path, "give one distribution, not '" + kind + "' and '" + k + "'");
          kind = k;
        }
      }
      if (kind.empty())
        fail(src, spec, path,
             "no distribution; allowed: uniform, normal, choice, scale_uniform, scale_normal");
      VaryKey v;
      v.key = key;
      v.distribution = parse_distribution(src, spec, path, kind);
      if (const YAML::Node p = spec["per_dof"]) {
        if (!p.IsScalar() || (p.Scalar() != "true" && p.Scalar() != "false")) {
          fail(src, p, path + ".per_dof", "allowed: true or false");
        }
        v.per_dof = p.Scalar() == "true";
      }
      std::vector<double> base;
      const bool numeric_base = base_values(base_node, base);
      if (v.distribution.kind == Distribution::Kind::kChoice) {
        for (const std::string& c : v.distribution.choices) {
          check_override(spec[kind], path, key,
                         v.per_dof ? "[" + c + "," + c + "," + c + "," + c + "]" : c);
        }
      } else {
        if (!numeric_base) {
          fail(src, e.first, path,
               "the base scenario's value is not a number or a list of 4 numbers; only numeric "
               "keys can be drawn from " +
                   kind);
        }
        if (is_scale(v.distribution.kind)) v.base = base;
        // The key must take a number (or, per DOF, a list of four).
        const std::vector<double> probe(4, base[0]);
        check_override(e.first, path, key,
                       v.per_dof ? list_text(base.size() == 4 ? base : probe)
                                 : (base.size() == 4 ? list_text(base) : format_double(base[0])));
      }
      study.vary.push_back(std::move(v));
    }
  }

  if (const YAML::Node n = root["samples"]) {
    const double s = number(src, n, "samples");
    if (!(s >= 1 && s <= 1e7 && s == std::floor(s))) {
      fail(src, n, "samples",
           format_double(s) + " is out of range; allowed: an integer 1..10000000");
    }
    study.samples = static_cast<std::int64_t>(s);
  } else {
    study.samples = study.sweep.empty() ? 100 : 1;
  }

  if (const YAML::Node sp = root["spec"]) {
    if (!sp.IsMap()) fail(src, sp, "spec", "allowed: a map of thresholds");
    check_keys(src, sp, "spec",
               {"tracking_rms_max", "tracking_max_max", "chattering_max", "control_energy_max"});
    const auto threshold = [&](const char* key, std::optional<double>& out) {
      if (const YAML::Node t = sp[key]) {
        out = number(src, t, std::string("spec.") + key);
        if (!(*out >= 0.0)) fail(src, t, std::string("spec.") + key, "allowed: >= 0");
      }
    };
    threshold("tracking_rms_max", study.spec.tracking_rms_max);
    threshold("tracking_max_max", study.spec.tracking_max_max);
    threshold("chattering_max", study.spec.chattering_max);
    threshold("control_energy_max", study.spec.control_energy_max);
  }
  return study;
}

Study load_study(const std::string& path) {
  const std::string text = read_text(path, "study");
  const std::string dir = fs::path(path).parent_path().string();
  return parse_study(text, path, dir.empty() ? "." : dir);
}

Sample draw_sample(const Study& study, std::int64_t index) {
  Sample s;
  s.index = index;
  // Grid point: index / samples, row-major over the sweep keys (last key fastest).
  std::int64_t point = index / study.samples;
  std::vector<std::size_t> grid(study.sweep.size());
  for (std::size_t k = study.sweep.size(); k-- > 0;) {
    const auto n = static_cast<std::int64_t>(study.sweep[k].values.size());
    grid[k] = static_cast<std::size_t>(point % n);
    point /= n;
  }
  for (std::size_t k = 0; k < study.sweep.size(); ++k) {
    const std::string& value = study.sweep[k].values[grid[k]];
    s.values.push_back(value);
    s.overrides.push_back(study.sweep[k].key + "=" + value);
  }
  const auto u = static_cast<std::uint64_t>(index);
  for (std::size_t k = 0; k < study.vary.size(); ++k) {
    const VaryKey& v = study.vary[k];
    const Distribution& d = v.distribution;
    const int draws = v.per_dof ? 4 : 1;
    std::vector<double> x(static_cast<std::size_t>(draws));
    for (int j = 0; j < draws; ++j) x[j] = draw(d, study.seed, u, k, static_cast<std::uint64_t>(j));
    if (d.kind == Distribution::Kind::kChoice) {
      std::string list = "[";
      for (int j = 0; j < draws; ++j) {
        const std::string& c = d.choices[static_cast<std::size_t>(x[j])];
        s.values.push_back(c);
        list += (j > 0 ? "," : "") + c;
      }
      s.overrides.push_back(v.key + "=" + (v.per_dof ? list + "]" : s.values.back()));
      continue;
    }
    for (const double xj : x) s.values.push_back(format_double(xj));
    std::vector<double> value;
    if (is_scale(d.kind)) {
      // Factor times the base: one factor for all DOF, or one per DOF.
      const std::size_t n = std::max<std::size_t>(v.base.size(), x.size());
      for (std::size_t j = 0; j < n; ++j) {
        value.push_back(v.base[v.base.size() == 1 ? 0 : j] * x[x.size() == 1 ? 0 : j]);
      }
    } else {
      value = x;
    }
    s.overrides.push_back(v.key + "=" +
                          (value.size() == 1 ? format_double(value[0]) : list_text(value)));
  }
  return s;
}

const char* status_name(StudyRun::Status status) {
  switch (status) {
    case StudyRun::Status::kOk:
      return "ok";
    case StudyRun::Status::kDiverged:
      return "diverged";
    case StudyRun::Status::kFailed:
      return "failed";
  }
  return "failed";
}

Scenario sample_scenario(const Study& study, const Sample& sample) {
  return resolve(study, sample.overrides);
}

namespace {
StudyRun run_controller(const Scenario& scenario, std::int64_t sample, const std::string& name,
                        LogSink* sink) {
  StudyRun run;
  run.sample = sample;
  run.controller = name;
  const NamedController* c = scenario.find(name);
  if (c == nullptr) {
    run.status = StudyRun::Status::kFailed;
    run.reason = "no controller '" + name + "' in the sample's scenario";
    return run;
  }
  try {
    ClosedLoopParameters parameters = scenario.loop;
    parameters.controller = c->parameters;
    parameters.sampling = c->sampling;
    const ClosedLoop loop(parameters);
    const SimulationResult result = simulate(loop, scenario.initial, scenario.simulation, sink);
    if (result.ok) {
      run.metrics = result.metrics;
    } else {
      run.status = StudyRun::Status::kDiverged;
      run.reason = "at t = " + format_double(result.fault.time) +
                   " s: " + state_name(result.fault.state_index) + " = " +
                   format_double(result.fault.value) +
                   " (non-finite or beyond simulation.divergence_limit = " +
                   format_double(scenario.simulation.divergence_limit) + ")";
    }
  } catch (const std::exception& e) {
    run.status = StudyRun::Status::kFailed;
    run.reason = e.what();
  }
  return run;
}
}  // namespace

std::vector<StudyRun> run_sample(const Study& study, std::int64_t index) {
  const Sample sample = draw_sample(study, index);
  std::vector<StudyRun> runs;
  Scenario scenario;
  try {
    scenario = sample_scenario(study, sample);
  } catch (const ScenarioError& e) {
    for (const std::string& c : study.controllers) {
      runs.push_back({index, c, StudyRun::Status::kFailed, e.what(), {}});
    }
    return runs;
  }
  for (const std::string& c : study.controllers) {
    runs.push_back(run_controller(scenario, index, c, nullptr));
  }
  return runs;
}

void rerun_with_log(const Study& study, std::int64_t sample, const std::string& controller,
                    const std::string& csv_path) {
  const Scenario scenario = sample_scenario(study, draw_sample(study, sample));
  CsvLog csv(csv_path);
  const StudyRun run = run_controller(scenario, sample, controller, &csv);
  if (run.status == StudyRun::Status::kOk) {
    csv.commit();
  } else {
    csv.commit_partial();
  }
}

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
