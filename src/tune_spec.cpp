// The tuning file read and validated (docs/tuning.md): its keys from the key table
// (tune_keys.cpp), the base scenario, `set` and the draws read by the study file's reader
// (study_reader.hpp), the tuned keys looked up in the base scenario's field lists, metrics by
// the metric list.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "rovsmc/output_file.hpp"
#include "scenario_tree.hpp"
#include "study_reader.hpp"
#include "tune.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;
using namespace detail;

// The keys directly under `section` ("" for the top): the next part of each path below it.
std::vector<std::string_view> keys_of(std::string_view section) {
  std::vector<std::string_view> out;
  for (const TuningKeyInfo& k : tuning_keys()) {
    std::string_view p = k.path;
    if (!section.empty()) {
      if (p.size() <= section.size() || p.substr(0, section.size()) != section ||
          p[section.size()] != '.') {
        continue;
      }
      p.remove_prefix(section.size() + 1);
    }
    p = p.substr(0, p.find('.'));
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw TuningError("cannot read tuning file '" + path +
                      "': " + std::generic_category().message(errno));
  }
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const MetricInfo& m : metric_list()) names.emplace_back(m.name);
  return names;
}

class TuningReader : public NodeReader {
 public:
  TuningReader(std::string_view source, std::string directory, WorkLimits limits)
      : NodeReader(source), directory_(std::move(directory)), limits_(std::move(limits)) {}

  Tuning tuning(const Tree& root, const std::string& text);

 private:
  double number(const Tree& node, const std::string& path) const {
    return NodeReader::number(node, path, Rule{[](double) { return true; }, ""});
  }
  using NodeReader::number;  // with `accepts` and `allowed`
  // The number keys of the key table directly in `section` ("" for the top) that `node`
  // gives, read with the table's range and allowed text into `t`.
  void read_numbers(const Tree& node, std::string_view section, Tuning& t) const {
    for (const TuningKeyInfo& k : tuning_keys()) {
      std::string_view name = k.path;
      if (!section.empty()) {
        if (!name.starts_with(section) || name.size() <= section.size() ||
            name[section.size()] != '.') {
          continue;
        }
        name.remove_prefix(section.size() + 1);
      }
      if (k.set == nullptr || name.find('.') != std::string_view::npos) continue;
      if (const Tree* v = node.find(name)) {
        k.set(t, number(*v, std::string(k.path), k.accepts, std::string(k.allowed)));
      }
    }
  }
  void section(const Tree& node, const std::string& path) const {
    if (node.kind != Tree::Kind::kMap) fail(node.origin, path, "allowed: a map");
    const std::vector<std::string_view> allowed = keys_of(path);
    check_keys(node, path, allowed);
  }

  void read_controller(const Tree& root, Tuning& t) const;
  void read_tuned(const Tree& node, Tuning& t) const;
  TunedKey read_tuned_key(const Key& key, const Tree& spec, const Tuning& t) const;
  void read_samples(const Tree& node, Tuning& t) const;
  MetricSelector read_metric(const Tree& node, const std::string& path, const Tuning& t) const;
  Aggregate read_aggregate(const Tree& node, const std::string& path) const;
  void read_objective(const Tree& node, Tuning& t) const;
  void read_constraints(const Tree& node, Tuning& t) const;
  void read_optimizer(const Tree& node, Tuning& t) const;
  void check_value(const Tuning& t, const Origin& at, const std::string& path,
                   const std::string& key, const std::string& value,
                   const std::vector<double>& numbers) const;

  std::string directory_;
  WorkLimits limits_;  // the study's (Study::limits)
};

Tuning TuningReader::tuning(const Tree& root, const std::string& text) {
  if (root.kind != Tree::Kind::kMap)
    fail(root.origin, "", "a tuning file is a map; see docs/tuning.md");
  const std::vector<std::string_view> top = keys_of("");
  check_keys(root, "", top);
  Tuning t;
  t.source = std::string(source());
  t.text = text;
  t.study.source = t.source;
  t.study.text = text;
  t.study.limits = limits_;
  read_base_and_set(root, source(), directory_, t.study);
  read_controller(root, t);
  t.study.samples = 1;
  if (const Tree* s = root.find("samples")) read_samples(*s, t);
  const Tree* tune = root.find("tune");
  if (tune == nullptr) fail(root.origin, "tune", "required: the keys to tune");
  read_tuned(*tune, t);
  const Tree* objective = root.find("objective");
  if (objective == nullptr) fail(root.origin, "objective", "required: the metric to minimize");
  read_objective(*objective, t);
  if (const Tree* c = root.find("constraints")) read_constraints(*c, t);
  if (const Tree* h = root.find("constraint_handling")) {
    static constexpr std::array<std::string_view, 2> kHandling{"penalty", "optimizer"};
    t.handling = name_in(*h, "constraint_handling", "constraint handling", "a constraint handling",
                         kHandling) == "optimizer"
                     ? Tuning::Handling::kOptimizer
                     : Tuning::Handling::kPenalty;
  }
  read_numbers(root, "", t);
  t.algorithm = &tuning_algorithms()[0];
  if (const Tree* o = root.find("optimizer")) read_optimizer(*o, t);
  if (t.handling == Tuning::Handling::kOptimizer) {
    const Tree* h = root.find("constraint_handling");
    if (t.constraints.empty()) {
      fail(h->origin, "constraint_handling", "optimizer, but there are no constraints",
           "penalty, or give constraints");
    }
    if (!t.algorithm->constraints) {
      fail(h->origin, "constraint_handling",
           "optimizer: " + std::string(t.algorithm->name) + " takes no constraints",
           "penalty, or optimizer.algorithm cobyla or isres");
    }
  }
  return t;
}

void TuningReader::read_controller(const Tree& root, Tuning& t) const {
  std::vector<std::string> known;
  for (const NamedController& c : t.study.base.controllers) known.push_back(c.name);
  const Tree* c = root.find("controller");
  if (c == nullptr) {
    if (known.size() != 1) {
      fail(root.origin, "controller",
           "required: the base scenario has " + std::to_string(known.size()) + " controllers",
           listed(std::vector<std::string_view>(known.begin(), known.end())));
    }
    t.controller = known[0];
  } else {
    t.controller = text(*c, "controller", "a controller of the base scenario");
    if (t.study.base.find(t.controller) == nullptr) {
      fail(c->origin, "controller",
           "'" + t.controller + "' is not a controller of the base scenario" +
               did_you_mean(t.controller, known));
    }
  }
  t.study.controllers = {t.controller};
}

void TuningReader::check_value(const Tuning& t, const Origin& at, const std::string& path,
                               const std::string& key, const std::string& value,
                               const std::vector<double>& numbers) const {
  // Set typed on the base read at load when the key takes it; else (or when refused, for the
  // reader's message) read as text.
  if (with_set(t.study, {key + "=" + value}, {numbers}).resolved) return;
  try {
    std::vector<std::string> overrides = t.study.set;
    overrides.push_back(key + "=" + value);
    if (t.study.base_file.empty()) {
      (void)default_scenario_with(overrides, t.study.limits);
    } else {
      (void)parse_scenario(t.study.base_text, t.study.base_file, overrides, t.study.limits);
    }
  } catch (const ScenarioError& e) {
    fail(at, path, "the value " + value + " does not apply: " + e.what());
  }
}

void TuningReader::read_tuned(const Tree& node, Tuning& t) const {
  if (node.kind != Tree::Kind::kMap || node.keys.empty() || node.keys.size() > 20) {
    fail(node.origin, "tune", "allowed: a map of 1 to 20 scenario keys to {min, max, ...}");
  }
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    t.keys.push_back(read_tuned_key(node.keys[i], node.children[i], t));
  }
}

TunedKey TuningReader::read_tuned_key(const Key& k, const Tree& spec, const Tuning& t) const {
  const std::string path = "tune." + k.name;
  const KeyLookup found = lookup(t.study.base, k.name);
  if (!found.why.empty()) fail(k.origin, path, found.why);
  if (found.base.empty()) {
    fail(k.origin, path,
         "the base scenario's value is not a number or a list of 4 numbers; only numeric keys "
         "can be tuned");
  }
  for (const VaryKey& v : t.study.vary) {
    if (v.key == k.name) {
      fail(k.origin, path, "is also drawn in samples.vary; tune a key or draw it, not both");
    }
  }
  if (spec.kind != Tree::Kind::kMap) fail(spec.origin, path, "allowed: {min: A, max: B, ...}");
  const std::vector<std::string_view> allowed = keys_of("tune.KEY");
  check_keys(spec, path, allowed);
  TunedKey key;
  key.key = k.name;
  const Tree* lo = spec.find("min");
  const Tree* hi = spec.find("max");
  if (lo == nullptr || hi == nullptr) fail(spec.origin, path, "min and max are required");
  key.min = number(*lo, path + ".min");
  key.max = number(*hi, path + ".max");
  if (!(key.min < key.max)) {
    fail(hi->origin, path + ".max",
         "max = " + format_double(key.max) + " is not above min = " + format_double(key.min),
         "min < max");
  }
  if (const Tree* s = spec.find("scale")) {
    static constexpr std::array<std::string_view, 2> kScales{"linear", "log"};
    if (name_in(*s, path + ".scale", "scale", "a scale", kScales) == "log") {
      key.scale = TunedKey::Scale::kLog;
      if (!(key.min > 0.0)) {
        fail(lo->origin, path + ".min", "min = " + format_double(key.min) + " with scale log",
             "min > 0 with scale log");
      }
    }
  }
  if (const Tree* p = spec.find("per_dof")) key.per_dof = boolean(*p, path + ".per_dof");
  const std::vector<double>& base = found.base;
  if (key.per_dof && base.size() == 1 && !spec.find("start")) {
    key.start.assign(4, base[0]);
  } else if (!spec.find("start")) {
    if (base.size() == 4 && !key.per_dof) {
      fail(k.origin, path,
           "the base scenario has four different values; give per_dof: true, or a start");
    }
    key.start = base;
  } else {
    const Tree& s = *spec.find("start");
    if (key.per_dof && s.kind == Tree::Kind::kList) {
      if (s.children.size() != 4) fail(s.origin, path + ".start", "allowed: 4 numbers");
      for (std::size_t j = 0; j < 4; ++j) {
        key.start.push_back(number(s.children[j], path + ".start[" + std::to_string(j) + "]"));
      }
    } else {
      const double v = number(s, path + ".start");
      key.start.assign(key.per_dof ? 4 : 1, v);
    }
  }
  for (std::size_t j = 0; j < key.start.size(); ++j) {
    if (!(key.start[j] >= key.min && key.start[j] <= key.max)) {
      const Tree* s = spec.find("start");
      fail(s ? s->origin : k.origin, path + ".start",
           (s ? "start " : "the base scenario's value (the default start) ") +
               format_double(key.start[j]) + " is outside [min, max]",
           "[" + format_double(key.min) + ", " + format_double(key.max) + "]");
    }
  }
  // The key takes the bounds (and so every value between: the scenario's ranges are intervals).
  // A scalar key refuses a list of four: per_dof on a key that is not per DOF.
  for (const double v : {key.min, key.max}) {
    const std::string value = key.per_dof ? "[" + format_double(v) + "," + format_double(v) + "," +
                                                format_double(v) + "," + format_double(v) + "]"
                                          : format_double(v);
    check_value(t, (v == key.min ? lo : hi)->origin, path + (v == key.min ? ".min" : ".max"),
                k.name, value, std::vector<double>(key.per_dof ? 4 : 1, v));
  }
  return key;
}

void TuningReader::read_samples(const Tree& node, Tuning& t) const {
  section(node, "samples");
  if (const Tree* v = node.find("vary")) read_vary(*v, source(), "samples.vary", t.study);
  t.study.samples = t.study.vary.empty() ? 1 : 16;
  read_numbers(node, "samples", t);  // count, held_out, seed
}

MetricSelector TuningReader::read_metric(const Tree& node, const std::string& path,
                                         const Tuning& t) const {
  MetricSelector s;
  s.text = text(node, path, "METRIC or METRIC.PART, a metric of metrics.json");
  const std::size_t dot = s.text.find('.');
  const std::string name = s.text.substr(0, dot);
  s.metric = find_metric(name);
  if (s.metric == nullptr) {
    fail(node.origin, path, "no metric '" + name + "'" + did_you_mean(name, metric_names()));
  }
  if (s.metric->shape == MetricShape::kScalar) {
    if (dot != std::string::npos) {
      fail(node.origin, path, "'" + name + "' is one number; it has no parts", name);
    }
    s.reduce = MetricSelector::Reduce::kScalar;
    return s;
  }
  Metrics shape;
  shape.thruster_count = static_cast<int>(resolved_layout(t.study.base.loop.thrusters).size());
  std::vector<std::string> parts = s.metric->components(shape);
  parts.insert(parts.end(), {"sum", "max", "mean"});
  const std::string part = dot == std::string::npos ? std::string() : s.text.substr(dot + 1);
  if (dot == std::string::npos) {
    fail(node.origin, path,
         "'" + name + "' has a value per " +
             (s.metric->shape == MetricShape::kPerDof ? "DOF" : "thruster") +
             "; name one, or a reduction",
         name + "." + parts.front() + ", ..., " + name + ".sum, .max or .mean");
  }
  const auto it = std::find(parts.begin(), parts.end(), part);
  if (it == parts.end()) {
    fail(node.origin, path,
         "'" + name + "' has no part '" + part + "'" + did_you_mean(part, parts));
  }
  if (part == "sum") {
    s.reduce = MetricSelector::Reduce::kSum;
  } else if (part == "max") {
    s.reduce = MetricSelector::Reduce::kMax;
  } else if (part == "mean") {
    s.reduce = MetricSelector::Reduce::kMean;
  } else {
    s.reduce = MetricSelector::Reduce::kComponent;
    s.component = static_cast<std::size_t>(it - parts.begin());
  }
  return s;
}

Aggregate TuningReader::read_aggregate(const Tree& node, const std::string& path) const {
  const std::string& v = text(node, path, "mean, max or pP (0 <= P <= 100)");
  Aggregate a;
  if (v == "mean") return a;
  if (v == "max") {
    a.kind = Aggregate::Kind::kMax;
    return a;
  }
  double p = -1.0;
  if (v.size() >= 2 && v[0] == 'p' && parse_number(v.substr(1), p) == NumberStatus::kOk &&
      p >= 0.0 && p <= 100.0) {
    a.kind = Aggregate::Kind::kPercentile;
    a.percentile = p;
    return a;
  }
  fail(node.origin, path, "'" + v + "' is not an aggregate",
       "mean, max or pP with 0 <= P <= 100 (p90: the 90th percentile)");
}

void TuningReader::read_objective(const Tree& node, Tuning& t) const {
  std::vector<const Tree*> terms;
  if (node.kind == Tree::Kind::kMap) {
    terms.push_back(&node);
  } else if (node.kind == Tree::Kind::kList && !node.children.empty()) {
    for (const Tree& c : node.children) terms.push_back(&c);
  } else {
    fail(node.origin, "objective", "allowed: {metric: M, aggregate: A, weight: W} or a list");
  }
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const Tree& term = *terms[i];
    const std::string path =
        node.kind == Tree::Kind::kList ? "objective[" + std::to_string(i) + "]" : "objective";
    if (term.kind != Tree::Kind::kMap) fail(term.origin, path, "allowed: {metric: M, ...}");
    check_keys(term, path, keys_of("objective"));
    ObjectiveTerm o;
    const Tree* m = term.find("metric");
    if (m == nullptr) fail(term.origin, path + ".metric", "required");
    o.metric = read_metric(*m, path + ".metric", t);
    if (const Tree* a = term.find("aggregate"))
      o.aggregate = read_aggregate(*a, path + ".aggregate");
    if (const Tree* w = term.find("weight")) {
      o.weight = number(
          *w, path + ".weight", [](double x) { return x > 0.0; }, "> 0");
    }
    t.objective.push_back(std::move(o));
  }
}

void TuningReader::read_constraints(const Tree& node, Tuning& t) const {
  if (node.kind != Tree::Kind::kList) {
    fail(node.origin, "constraints", "allowed: a list of {metric: M, aggregate: A, max: B}");
  }
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const Tree& c = node.children[i];
    const std::string path = "constraints[" + std::to_string(i) + "]";
    if (c.kind != Tree::Kind::kMap) fail(c.origin, path, "allowed: {metric: M, max: B, ...}");
    check_keys(c, path, keys_of("constraints"));
    Constraint k;
    const Tree* m = c.find("metric");
    if (m == nullptr) fail(c.origin, path + ".metric", "required");
    k.metric = read_metric(*m, path + ".metric", t);
    if (const Tree* a = c.find("aggregate")) k.aggregate = read_aggregate(*a, path + ".aggregate");
    const Tree* b = c.find("max");
    if (b == nullptr) fail(c.origin, path + ".max", "required: the bound");
    k.max = number(*b, path + ".max");
    t.constraints.push_back(std::move(k));
  }
}

void TuningReader::read_optimizer(const Tree& node, Tuning& t) const {
  section(node, "optimizer");
  if (const Tree* a = node.find("algorithm")) {
    std::vector<std::string_view> names;
    for (const TuningAlgorithm& x : tuning_algorithms()) names.push_back(x.name);
    const std::string& name =
        name_in(*a, "optimizer.algorithm", "algorithm", "an algorithm", names);
    for (const TuningAlgorithm& x : tuning_algorithms()) {
      if (x.name == name) t.algorithm = &x;
    }
  }
  read_numbers(node, "optimizer", t);  // max_evaluations, max_time, seed, ...
}

}  // namespace

Tuning parse_tuning(const std::string& text, const std::string& source_name,
                    const std::string& directory, const WorkLimits& limits) {
  try {
    const Tree root = load_tree(
        text, source_name, Origin::Kind::kFile,
        {"a tuning file", "tuning keys (base, tune, objective, ...)", "YAML syntax error"});
    return TuningReader(source_name, directory, limits).tuning(root, text);
  } catch (const ScenarioError& e) {
    throw TuningError(e.what());
  }
}

Tuning load_tuning(const std::string& path, const WorkLimits& limits) {
  const std::string text = read_text(path);
  const std::string dir = fs::path(path).parent_path().string();
  return parse_tuning(text, path, dir.empty() ? "." : dir, limits);
}

}  // namespace rovsmc
