// The study specification: the study file read and validated (keys to vary and sweep, their
// distributions, the success specification), and each sample's draws and overrides.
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

constexpr std::array<const char*, 4> kDofNames{"x", "y", "z", "psi"};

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

Scenario sample_scenario(const Study& study, const Sample& sample) {
  return resolve(study, sample.overrides);
}

}  // namespace rovsmc
