// The study file read and validated (docs/studies.md): keys to vary and sweep, their
// distributions, the success specification. The file is read as the scenario's tree
// (scenario_tree.hpp: locations, input limits, numbers and fractions, did-you-mean), keys are
// looked up in the base scenario's field lists (study_key_lookup.cpp), and each value is checked
// by applying it to the base (study_overrides.hpp). The samples are drawn in study_samples.cpp.
#include "rovsmc/study.hpp"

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
#include "scenario_fields.hpp"
#include "scenario_files.hpp"
#include "scenario_tree.hpp"
#include "study_overrides.hpp"
#include "study_reader.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;
using namespace detail;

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

std::vector<std::string> thruster_names(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const ThrusterSpec& t : resolved_layout(scenario.loop.thrusters)) names.push_back(t.name);
  return names;
}

// The layouts that the values of one sweep or choice key give, kept in study.layouts (after the
// base's) when any of them has other thrusters than the base: a vehicle, a layout.
void add_layouts(Study& study, std::vector<StudyLayout> values) {
  if (study.layouts.empty()) return;
  const std::vector<std::string>& base = study.layouts.front().thrusters;
  if (std::none_of(values.begin(), values.end(),
                   [&](const StudyLayout& l) { return l.thrusters != base; })) {
    return;
  }
  for (StudyLayout& l : values) study.layouts.push_back(std::move(l));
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

constexpr std::array<std::string_view, 9> kStudyKeys = {
    "base", "set", "controllers", "samples", "seed", "vary", "sweep", "spec", "keep_worst"};
constexpr std::array<std::string_view, 5> kDistributions = {"uniform", "normal", "choice",
                                                            "scale_uniform", "scale_normal"};
constexpr std::array<std::string_view, 6> kVaryKeys = {"uniform",       "normal",       "choice",
                                                       "scale_uniform", "scale_normal", "per_dof"};
constexpr std::array<std::string_view, 4> kNormalKeys = {"mean", "std", "min", "max"};
// The spec's keys, as check_keys takes them: kSpecThresholds's.
constexpr std::array<std::string_view, kSpecThresholds.size()> kSpecKeys = [] {
  std::array<std::string_view, kSpecThresholds.size()> keys{};
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = kSpecThresholds[i].key;
  return keys;
}();

// Reads a study file's tree. Its messages are the scenario's: `FILE:LINE:COLUMN: KEY: ...`.
class StudyReader : public NodeReader {
 public:
  StudyReader(std::string_view source, std::string directory, std::string vary_path = "vary",
              WorkLimits limits = {})
      : NodeReader(source),
        directory_(std::move(directory)),
        vary_path_(std::move(vary_path)),
        limits_(std::move(limits)) {}

  Study study(const Tree& root, const std::string& text);
  void read_base_and_set(const Tree& root, Study& study) const;
  void read_vary(const Tree& node, Study& study) const;

 private:
  double number(const Tree& node, const std::string& path) const {
    return NodeReader::number(node, path, kAnyFinite);
  }
  // The study's own rules: "V is out of range; allowed: ALLOWED" unless `accepts`.
  using NodeReader::number;
  // A list of `size` items (0: any number but none), else fails with `problem`.
  const std::vector<Tree>& items(const Tree& node, const std::string& path, std::size_t size,
                                 std::string_view problem) const {
    const bool ok = node.kind == Tree::Kind::kList &&
                    (size == 0 ? !node.children.empty() : node.children.size() == size);
    if (!ok) fail(node.origin, path, problem);
    return node.children;
  }
  const std::string& scalar(const Tree& node, const std::string& path,
                            std::string_view problem) const {
    if (node.kind != Tree::Kind::kScalar) fail(node.origin, path, problem);
    return node.scalar;
  }

  void read_controllers(const Tree& root, Study& study) const;
  void read_sweep(const Tree& node, Study& study) const;
  VaryKey read_vary_key(const Key& key, const Tree& spec, Study& study) const;
  Distribution read_distribution(const Tree& spec, const std::string& path,
                                 const std::string& name) const;
  std::vector<std::string> read_sweep_values(const Tree& spec, const std::string& path) const;
  void read_spec(const Tree& node, StudySpec& spec) const;
  // Checks that KEY=VALUE applies to the base scenario; returns the scenario it gives.
  Scenario check_override(const Study& study, const Origin& at, const std::string& path,
                          const std::string& key, const std::string& value) const;
  // The base value of a key the study names, or a failure located at `at`.
  KeyLookup check_key(const Study& study, const Key& at, const std::string& path) const;

  std::string directory_;
  std::string vary_path_;  // where the vary map is, for messages: "vary", "samples.vary"
  WorkLimits limits_;      // Study::limits
};

Study StudyReader::study(const Tree& root, const std::string& text) {
  if (root.kind != Tree::Kind::kMap)
    fail(root.origin, "", "a study file is a map; see docs/studies.md");
  check_keys(root, "", kStudyKeys);
  Study study;
  study.source = std::string(source());
  study.text = text;
  study.limits = limits_;
  read_base_and_set(root, study);
  read_controllers(root, study);

  const auto integer = [&](const char* key, double lo, double hi,
                           const std::string& hi_text) -> std::optional<double> {
    const Tree* n = root.find(key);
    if (n == nullptr) return std::nullopt;
    return number(
        *n, key, [&](double v) { return v >= lo && v <= hi && v == std::floor(v); },
        "an integer " + format_double(lo) + ".." + hi_text);
  };
  if (const auto v = integer("seed", 0, 9007199254740992.0, format_double(9007199254740992.0))) {
    study.seed = static_cast<std::uint64_t>(*v);
  }
  if (const auto v = integer("keep_worst", 0, 1000, "1000"))
    study.keep_worst = static_cast<int>(*v);
  if (const Tree* sw = root.find("sweep")) read_sweep(*sw, study);
  if (const Tree* va = root.find("vary")) read_vary(*va, study);
  const auto count = [&](const char* key, const SampleCountRule& rule) -> std::optional<double> {
    const Tree* n = root.find(key);
    if (n == nullptr) return std::nullopt;
    return number(
        *n, key, [&](double v) { return rule.accepts(v); }, rule.allowed());
  };
  if (const auto v = count("samples", kStudySamples)) {
    study.samples = static_cast<std::int64_t>(*v);
  } else {
    study.samples =
        study.sweep.empty() ? kStudySamples.fallback : kStudySamples.fallback_with_sweep;
  }
  if (const Tree* sp = root.find("spec")) read_spec(*sp, study.spec);
  return study;
}

void StudyReader::read_base_and_set(const Tree& root, Study& study) const {
  if (const Tree* b = root.find("base")) {
    fs::path p(scalar(*b, "base", "allowed: a scenario file path"));
    if (p.is_relative()) p = fs::path(directory_) / p;
    study.base_file = p.lexically_normal().string();
    try {
      study.base_text = read_text(study.base_file, "base scenario");
    } catch (const StudyError& e) {
      fail(b->origin, "base", e.what());
    }
  }
  const Tree* set = root.find("set");
  if (set != nullptr) {
    if (set->kind != Tree::Kind::kList) {
      fail(set->origin, "set", "allowed: a list of KEY.PATH=VALUE strings");
    }
    for (const Tree& e : set->children) {
      if (e.kind != Tree::Kind::kScalar || e.scalar.find('=') == std::string::npos) {
        fail(e.origin, "set", "allowed: KEY.PATH=VALUE");
      }
      study.set.push_back(e.scalar);
    }
  }
  try {
    auto resolved = std::make_shared<ResolvedScenario>(
        resolve_scenario(study.base_text, study.base_file, study.set, study.limits));
    study.base = resolved->scenario;
    study.resolved = std::move(resolved);
  } catch (const ScenarioError& e) {
    const Tree* at = set ? set : root.find("base");
    fail(at ? at->origin : root.origin, "", std::string("base scenario: ") + e.what());
  }
  study.layouts = {{"", "", thruster_names(study.base)}};
}

void StudyReader::read_controllers(const Tree& root, Study& study) const {
  std::vector<std::string> known;
  for (const NamedController& c : study.base.controllers) known.push_back(c.name);
  const Tree* c = root.find("controllers");
  if (c == nullptr) {
    study.controllers = known;
    return;
  }
  for (const Tree& e : items(*c, "controllers", 0,
                             "allowed: a non-empty list of the base scenario's controllers")) {
    const std::string name = e.kind == Tree::Kind::kScalar ? e.scalar : std::string();
    if (study.base.find(name) == nullptr) {
      fail(e.origin, "controllers",
           "'" + name + "' is not a controller of the base scenario" + did_you_mean(name, known));
    }
    if (std::find(study.controllers.begin(), study.controllers.end(), name) !=
        study.controllers.end()) {
      fail(e.origin, "controllers", "'" + name + "' is listed twice");
    }
    study.controllers.push_back(name);
  }
}

Scenario StudyReader::check_override(const Study& study, const Origin& at, const std::string& path,
                                     const std::string& key, const std::string& value) const {
  const std::string text = key + "=" + value;
  if (std::optional<Scenario> typed = typed_scenario(study, {text}, {numbers_of(value)})) {
    return std::move(*typed);
  }
  try {
    return resolve(study, {text});
  } catch (const ScenarioError& e) {
    fail(at, path, std::string("the value ") + value + " does not apply: " + e.what());
  }
}

KeyLookup StudyReader::check_key(const Study& study, const Key& at, const std::string& path) const {
  KeyLookup found = lookup(study.base, at.name);
  if (!found.why.empty()) fail(at.origin, path, found.why);
  return found;
}

void StudyReader::read_sweep(const Tree& sw, Study& study) const {
  if (sw.kind != Tree::Kind::kMap || sw.keys.empty() || sw.keys.size() > 2) {
    fail(sw.origin, "sweep",
         "allowed: a map of one or two scenario keys to {values} or {linspace}");
  }
  for (std::size_t i = 0; i < sw.keys.size(); ++i) {
    const std::string& key = sw.keys[i].name;
    const std::string path = "sweep." + key;
    check_key(study, sw.keys[i], path);
    SweepKey s{key, read_sweep_values(sw.children[i], path)};
    std::vector<StudyLayout> layouts;
    for (const std::string& value : s.values) {
      layouts.push_back(
          {key, value,
           thruster_names(check_override(study, sw.children[i].origin, path, key, value))});
    }
    study.sweep.push_back(std::move(s));
    add_layouts(study, std::move(layouts));
  }
}

// The sweep values of one key.
std::vector<std::string> StudyReader::read_sweep_values(const Tree& spec,
                                                        const std::string& path) const {
  const Tree* given = spec.find("values");
  const Tree* linspace = spec.find("linspace");
  if (spec.kind != Tree::Kind::kMap || spec.keys.size() != 1 || (!given && !linspace)) {
    fail(spec.origin, path, "allowed: {values: [a, b, ...]} or {linspace: [lo, hi, n]}");
  }
  std::vector<std::string> values;
  if (given) {
    for (const Tree& e : items(*given, path + ".values", 0, "a non-empty list")) {
      values.push_back(scalar(e, path + ".values", "each value must be a scalar"));
    }
    return values;
  }
  const std::string at = path + ".linspace";
  const std::vector<Tree>& v = items(*linspace, at, 3, "allowed: [lo, hi, n]");
  const double lo = number(v[0], at + "[0]");
  const double hi = number(v[1], at + "[1]");
  const double n = number(
      v[2], at + "[2]", [](double x) { return x >= 2 && x <= 10000 && x == std::floor(x); },
      "integer 2..10000");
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

void StudyReader::read_vary(const Tree& va, Study& study) const {
  if (va.kind != Tree::Kind::kMap) {
    fail(va.origin, vary_path_, "allowed: a map of scenario keys to distributions");
  }
  for (std::size_t i = 0; i < va.keys.size(); ++i) {
    study.vary.push_back(read_vary_key(va.keys[i], va.children[i], study));
  }
}

VaryKey StudyReader::read_vary_key(const Key& k, const Tree& spec, Study& study) const {
  const std::string& key = k.name;
  const std::string path = vary_path_ + "." + key;
  for (const SweepKey& s : study.sweep) {
    if (s.key == key) fail(k.origin, path, "is also swept; vary or sweep a key, not both");
  }
  const KeyLookup base = check_key(study, k, path);
  if (spec.kind != Tree::Kind::kMap) {
    fail(spec.origin, path, "allowed: {uniform|normal|choice|scale_uniform|scale_normal: ...}");
  }
  check_keys(spec, path, kVaryKeys);
  std::string kind;
  for (std::string_view d : kDistributions) {
    if (spec.find(d) == nullptr) continue;
    if (!kind.empty()) {
      fail(spec.origin, path,
           "give one distribution, not '" + kind + "' and '" + std::string(d) + "'");
    }
    kind = d;
  }
  if (kind.empty()) {
    fail(spec.origin, path,
         "no distribution; allowed: uniform, normal, choice, scale_uniform, scale_normal");
  }
  VaryKey v;
  v.key = key;
  v.distribution = read_distribution(spec, path, kind);
  if (const Tree* p = spec.find("per_dof")) {
    if (p->kind != Tree::Kind::kScalar || (p->scalar != "true" && p->scalar != "false")) {
      fail(p->origin, path + ".per_dof", "allowed: true or false");
    }
    v.per_dof = p->scalar == "true";
  }
  if (v.distribution.kind == Distribution::Kind::kChoice) {
    std::vector<StudyLayout> layouts;
    for (const std::string& c : v.distribution.choices) {
      const Scenario chosen =
          check_override(study, spec.find(kind)->origin, path, key,
                         v.per_dof ? "[" + c + "," + c + "," + c + "," + c + "]" : c);
      if (!v.per_dof) layouts.push_back({key, c, thruster_names(chosen)});
    }
    add_layouts(study, std::move(layouts));
    return v;
  }
  if (base.base.empty()) {
    fail(k.origin, path,
         "the base scenario's value is not a number or a list of 4 numbers; only numeric keys can "
         "be drawn from " +
             kind);
  }
  if (is_scale(v.distribution.kind)) v.base = base.base;
  // The key must take a number (or, per DOF, a list of four).
  const std::vector<double>& b = base.base;
  const std::vector<double> probe(4, b[0]);
  check_override(study, k.origin, path, key,
                 v.per_dof ? list_text(b.size() == 4 ? b : probe)
                           : (b.size() == 4 ? list_text(b) : format_double(b[0])));
  return v;
}

Distribution StudyReader::read_distribution(const Tree& spec, const std::string& path,
                                            const std::string& name) const {
  Distribution d;
  d.kind = kind_of(name);
  const Tree& v = *spec.find(name);
  const std::string at = path + "." + name;
  switch (d.kind) {
    case Distribution::Kind::kUniform:
    case Distribution::Kind::kScaleUniform: {
      const std::vector<Tree>& lohi = items(v, at, 2, "allowed: [lo, hi]");
      d.lo = number(lohi[0], at + "[0]");
      d.hi = number(lohi[1], at + "[1]");
      if (!(d.lo <= d.hi)) {
        fail(v.origin, at, "lo = " + format_double(d.lo) + " > hi = " + format_double(d.hi),
             "lo <= hi");
      }
      break;
    }
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kScaleNormal: {
      if (v.kind != Tree::Kind::kMap) {
        fail(v.origin, at, "allowed: {mean: M, std: S, min: A, max: B}");
      }
      check_keys(v, at, kNormalKeys);
      if (!v.find("mean") || !v.find("std")) fail(v.origin, at, "mean and std are required");
      d.mean = number(*v.find("mean"), at + ".mean");
      d.std = number(
          *v.find("std"), at + ".std", [](double s) { return s > 0.0; }, "std > 0");
      if (const Tree* m = v.find("min")) d.min = number(*m, at + ".min");
      if (const Tree* m = v.find("max")) d.max = number(*m, at + ".max");
      if (!(d.min < d.max)) fail(v.origin, at, "min must be < max");
      const double mass =
          normal_cdf((d.max - d.mean) / d.std) - normal_cdf((d.min - d.mean) / d.std);
      if (!(mass >= 0.01)) {
        fail(
            v.origin, at,
            "[min, max] holds too little of the normal's probability (" + format_double(mass) + ")",
            "at least 0.01");
      }
      break;
    }
    case Distribution::Kind::kChoice:
      for (const Tree& c : items(v, at, 0, "allowed: a non-empty list")) {
        d.choices.push_back(scalar(c, at, "each choice must be a scalar"));
      }
      break;
  }
  return d;
}

void StudyReader::read_spec(const Tree& sp, StudySpec& spec) const {
  if (sp.kind != Tree::Kind::kMap) fail(sp.origin, "spec", "allowed: a map of thresholds");
  check_keys(sp, "spec", kSpecKeys);
  for (const SpecThreshold& t : kSpecThresholds) {
    if (const Tree* node = sp.find(t.key)) {
      const std::string path = "spec." + std::string(t.key);
      std::optional<double>& threshold = spec.*t.threshold;
      threshold = number(*node, path);
      if (!(*threshold >= 0.0)) fail(node->origin, path, "allowed: >= 0");
    }
  }
}

}  // namespace

Study parse_study(const std::string& text, const std::string& source_name,
                  const std::string& directory, const WorkLimits& limits) {
  try {
    const Tree root =
        load_tree(text, source_name, Origin::Kind::kFile,
                  {"a study file", "study keys (base, set, vary, ...)", "YAML syntax error"});
    return StudyReader(source_name, directory, "vary", limits).study(root, text);
  } catch (const ScenarioError& e) {
    throw StudyError(e.what());  // the tree's messages, about the study file
  }
}

void detail::read_base_and_set(const Tree& root, std::string_view source,
                               const std::string& directory, Study& study) {
  StudyReader(source, directory).read_base_and_set(root, study);
}

void detail::read_vary(const Tree& node, std::string_view source, const std::string& path,
                       Study& study) {
  StudyReader(source, "", path).read_vary(node, study);
}

Study load_study(const std::string& path, const WorkLimits& limits) {
  const std::string text = read_text(path, "study");
  const std::string dir = fs::path(path).parent_path().string();
  return parse_study(text, path, dir.empty() ? "." : dir, limits);
}

}  // namespace rovsmc
