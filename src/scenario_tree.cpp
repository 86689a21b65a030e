// The scenario's YAML tree (scenario_tree.hpp): messages, overrides, numbers, names and the
// NodeReader. The tree is built from yaml-cpp's events in scenario_yaml.cpp.
#include "scenario_tree.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include "number_text.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/scenario.hpp"

namespace rovsmc::detail {

const Key* Tree::key(std::string_view name) const {
  for (const Key& k : keys) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::string join(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string out(parent);
  out += '.';
  out += key;
  return out;
}

std::string describe(const Tree& node) {
  switch (node.kind) {
    case Tree::Kind::kNull:
      return "nothing (null)";
    case Tree::Kind::kScalar:
      return "'" + node.scalar + "'";
    case Tree::Kind::kList:
      return "a list of " + std::to_string(node.children.size()) +
             (node.children.size() == 1 ? " value" : " values");
    case Tree::Kind::kMap:
      return "a map";
  }
  return "?";
}

// `LOCATION: PATH: PROBLEM; allowed: ALLOWED`, leaving out the empty parts.
std::string message(std::string_view location, std::string_view path, std::string_view problem,
                    std::string_view allowed) {
  std::string out(location);
  out += ": ";
  if (!path.empty()) {
    out += path;
    out += ": ";
  }
  out += problem;
  if (!allowed.empty()) {
    out += "; allowed: ";
    out += allowed;
  }
  return out;
}

std::string location(const Origin& origin, std::string_view source) {
  switch (origin.kind) {
    case Origin::Kind::kFile:
      if (!origin.file.empty()) source = origin.file;
      return std::string(source) + ":" + std::to_string(origin.line) + ":" +
             std::to_string(origin.column);
    case Origin::Kind::kOverride:
      return "--set " + origin.override_text;
    case Origin::Kind::kDefault:
      break;
  }
  return std::string(source);
}

[[noreturn]] void fail(const Origin& at, std::string_view source, std::string_view path,
                       std::string_view problem, std::string_view allowed) {
  throw ScenarioError(message(location(at, source), path, problem, allowed));
}

[[noreturn]] void fail_too_large(std::string_view what, std::size_t bytes) {
  throw ScenarioError(message(what, "",
                              "is " + std::to_string(bytes) + " bytes; a scenario is a few KiB",
                              "at most " + std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)"));
}

// ---------------------------------------------------------------------------------------------
// Numbers: YAML decimals or a fraction a/b, always finite.

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

namespace {

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

NumberStatus parse_decimal(std::string_view text, double& out) {
  std::string_view s = trim(text);
  const std::string lower = lowercase(s);
  if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan") {
    return NumberStatus::kNonFinite;
  }
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return NumberStatus::kNotANumber;
  }
  if (s.empty()) return NumberStatus::kNotANumber;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  if (ec == std::errc::invalid_argument || ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (!std::isfinite(out)) return NumberStatus::kNonFinite;  // "inf", "nan" spelled out
  return NumberStatus::kOk;
}

}  // namespace

NumberStatus parse_number(std::string_view text, double& out) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return parse_decimal(text, out);
  if (text.find('/', slash + 1) != std::string_view::npos) return NumberStatus::kNotANumber;
  double numerator = 0.0;
  double denominator = 0.0;
  NumberStatus status = parse_decimal(text.substr(0, slash), numerator);
  if (status != NumberStatus::kOk) return status;
  status = parse_decimal(text.substr(slash + 1), denominator);
  if (status != NumberStatus::kOk) return status;
  if (denominator == 0.0) return NumberStatus::kZeroDivisor;
  out = numerator / denominator;
  return std::isfinite(out) ? NumberStatus::kOk : NumberStatus::kOutOfRange;
}

// Shortest text that parses back to exactly `value` (detail::shortest_text), with a ".0"
// before a bare exponent ("1.0e-300") so that YAML 1.1 readers (PyYAML) also see a float. For
// files and messages alike.
std::string number_text(double value) {
  std::string s = detail::shortest_text(value);
  const std::size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

// A value for a message: a suggested time such as 50.0002 without rounding noise.
std::string rounded(double value) {
  return detail::rounded_text(value);
}

// A size for a message: "2.4 GB" (decimal units, as disks are sold).
std::string bytes_text(double bytes) {
  std::array<char, 32> buffer;
  if (bytes >= 1e9) {
    std::snprintf(buffer.data(), buffer.size(), "%.3g GB", bytes / 1e9);
  } else if (bytes >= 1e6) {
    std::snprintf(buffer.data(), buffer.size(), "%.3g MB", bytes / 1e6);
  } else {
    std::snprintf(buffer.data(), buffer.size(), "%.0f bytes", bytes);
  }
  return buffer.data();
}

// ---------------------------------------------------------------------------------------------
// Keys: did-you-mean.

namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions of
// two adjacent characters count one edit each ("rnu" is one edit from "run"), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::string x = lowercase(a);
  const std::string y = lowercase(b);
  const std::size_t width = y.size() + 1;
  std::vector<std::size_t> d((x.size() + 1) * width);
  const auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * width + j]; };
  for (std::size_t i = 0; i <= x.size(); ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= y.size(); ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= x.size(); ++i) {
    for (std::size_t j = 1; j <= y.size(); ++j) {
      const std::size_t substitution = x[i - 1] == y[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + substitution});
      if (i > 1 && j > 1 && x[i - 1] == y[j - 2] && x[i - 2] == y[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  }
  return at(x.size(), y.size());
}

// The allowed key closest to a mistyped one, if any is close (or `key` is its prefix).
}  // namespace

std::string_view closest(std::string_view key, Keys allowed) {
  std::string_view best;
  std::size_t best_distance = 0;
  for (std::string_view candidate : allowed) {
    const std::size_t d = edit_distance(key, candidate);
    const std::size_t longest = std::max(key.size(), candidate.size());
    const std::size_t threshold = longest <= 4 ? 1 : (longest <= 12 ? 2 : 3);
    const bool prefix = key.size() >= 3 && candidate.substr(0, key.size()) == key;
    if ((d <= threshold || prefix) && (best.empty() || d < best_distance)) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

std::string listed(Keys allowed) {
  std::string list;
  for (std::string_view candidate : allowed) {
    if (!list.empty()) list += ", ";
    list += candidate;
  }
  return list;
}

// "; did you mean 'mass'?" when a key is close, else "; allowed: a, b, c".
std::string suggestion(std::string_view key, Keys allowed) {
  if (const std::string_view best = closest(key, allowed); !best.empty()) {
    return "; did you mean '" + std::string(best) + "'?";
  }
  return "; allowed: " + listed(allowed);
}

// The key's own name in a path: "controllers.antsmc.law.alpha[2]" -> "alpha".
namespace {

std::string_view leaf(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  if (dot != std::string_view::npos) path.remove_prefix(dot + 1);
  const std::size_t bracket = path.find('[');
  if (bracket != std::string_view::npos) path = path.substr(0, bracket);
  return path;
}

}  // namespace

std::string allowed_text(const Rule& rule, std::string_view path) {
  std::string out(rule.allowed);
  const std::size_t brace = out.find("{}");
  if (brace != std::string::npos) out.replace(brace, 2, leaf(path));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Overrides: `KEY.PATH=VALUE` replaces or creates one node of the tree.

namespace {

// The item called `name` of a list of maps with `name` keys (a layout's thrusters): what an
// override's path part selects in a list. Setting a whole item would lose or rename it.
template <class Bad>
Tree& named_item(Tree& list, const std::string& name, bool last, const std::string& key,
                 const std::string& path, const Bad& bad) {
  std::vector<std::string> names;
  for (Tree& item : list.children) {
    const Tree* n = item.kind == Tree::Kind::kMap ? item.find("name") : nullptr;
    if (n == nullptr || n->kind != Tree::Kind::kScalar) continue;
    if (n->scalar == name) {
      if (last) {
        throw bad("cannot set " + key + " whole; set one of its keys (--set " + key +
                  ".KEY=VALUE) or the whole list (--set " + path + "=[...])");
      }
      return item;
    }
    names.push_back(n->scalar);
  }
  if (names.empty()) {
    throw bad("cannot set " + key + ": " + path + " is " + describe(list) +
              " without named items; set it whole, e.g. --set " + path + "=...");
  }
  throw bad("cannot set " + key + ": " + path + " has no item named '" + name + "'" +
            did_you_mean(name, names));
}

}  // namespace

void apply_override(Tree& root, const std::string& text, bool seed_controllers) {
  if (text.size() > kMaxScenarioBytes) {
    fail_too_large("--set " + text.substr(0, 40) + "...", text.size());
  }
  const auto bad = [&](std::string_view problem) -> ScenarioError {
    return ScenarioError("--set " + text + ": " + std::string(problem));
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw bad("expected KEY.PATH=VALUE, e.g. simulation.duration=5");
  }
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  if (key.empty()) throw bad("empty key; expected KEY.PATH=VALUE, e.g. simulation.duration=5");
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (parts.back().empty()) throw bad("empty name in key path '" + key + "'");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  Origin origin;
  origin.kind = Origin::Kind::kOverride;
  origin.override_text = text;
  const std::string value_text = text.substr(eq + 1);
  Tree value = load_value(text, value_text, key, origin);

  // Walk to the target, creating missing maps on the way, then replace or add the target.
  Tree* node = &root;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (node->kind == Tree::Kind::kNull) node->kind = Tree::Kind::kMap;  // an empty section
    if (node->kind == Tree::Kind::kList) {
      node = &named_item(*node, parts[i], i + 1 == parts.size(), key, path, bad);
      path = join(path, parts[i]);
      continue;
    }
    if (node->kind != Tree::Kind::kMap) {
      throw bad("cannot set " + key + ": " + path + " is " + describe(*node) +
                ", not a map; set it whole, e.g. --set " + path + "=...");
    }
    const std::string& name = parts[i];
    path = join(path, name);
    Tree* child = node->find(name);
    if (child == nullptr) {
      Tree created;
      created.origin = origin;
      created.kind = Tree::Kind::kMap;
      // A file without `controllers` runs the default set: an override of one controller's key
      // edits that set instead of replacing it.
      if (i == 0 && name == "controllers" && parts.size() > 1 && seed_controllers) {
        Tree defaults = load_tree(default_scenario_yaml(), kDefaultSource, Origin::Kind::kDefault);
        created = std::move(*defaults.find("controllers"));
      }
      node->keys.push_back({name, origin});
      node->children.push_back(std::move(created));
      child = &node->children.back();
    }
    node = child;
  }
  *node = std::move(value);
}

// ---------------------------------------------------------------------------------------------
// NodeReader.

namespace {

// A fraction is shown with its value: "9/4 = 2.25".
std::string shown(const Tree& node, double value) {
  if (node.scalar.find('/') != std::string::npos) {
    return std::string(trim(node.scalar)) + " = " + number_text(value);
  }
  return number_text(value);
}

}  // namespace

std::string NodeReader::out_of_range(double value) {
  return format_double(value) + " is out of range";
}

double NodeReader::number(const Tree& node, const std::string& path, const Rule& rule) const {
  if (node.kind != Tree::Kind::kScalar) {
    fail(node.origin, path, "expected a number, found " + describe(node));
  }
  double value = 0.0;
  switch (parse_number(node.scalar, value)) {
    case NumberStatus::kOk:
      break;
    case NumberStatus::kNotANumber:
      fail(node.origin, path,
           "expected a number (or a fraction such as 9/7), found " + describe(node));
    case NumberStatus::kNonFinite:
      fail(node.origin, path, describe(node) + " is not a finite number", "a finite number");
    case NumberStatus::kOutOfRange:
      fail(node.origin, path, describe(node) + " is outside the range of a double",
           "a finite number");
    case NumberStatus::kZeroDivisor:
      fail(node.origin, path, describe(node) + " divides by zero", "a/b with b != 0");
  }
  if (!rule.accepts(value)) {
    fail(node.origin, path, shown(node, value) + " is out of range", allowed_text(rule, path));
  }
  return value;
}

Vec4 NodeReader::vec4(const Tree& node, const std::string& path, const Rule& rule) const {
  if (node.kind == Tree::Kind::kScalar) return Vec4::Constant(number(node, path, rule));
  if (node.kind != Tree::Kind::kList || node.children.size() != kDof) {
    fail(node.origin, path,
         "expected a number or a list of 4 numbers (one per DOF), found " + describe(node));
  }
  Vec4 v;
  for (int i = 0; i < kDof; ++i) {
    v[i] = number(node.children[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]",
                  rule);
  }
  return v;
}

Vec3 NodeReader::vec3(const Tree& node, const std::string& path, const Rule& rule) const {
  if (node.kind != Tree::Kind::kList || node.children.size() != 3) {
    fail(node.origin, path, "expected a list of 3 numbers [x, y, z], found " + describe(node));
  }
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    v[i] = number(node.children[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]",
                  rule);
  }
  return v;
}

const std::string& NodeReader::text(const Tree& node, const std::string& path,
                                    std::string_view allowed) const {
  if (node.kind != Tree::Kind::kScalar) {
    fail(node.origin, path, "expected a name, found " + describe(node), allowed);
  }
  return node.scalar;
}

bool NodeReader::boolean(const Tree& node, const std::string& path) const {
  if (node.kind == Tree::Kind::kScalar && node.scalar == "true") return true;
  if (node.kind == Tree::Kind::kScalar && node.scalar == "false") return false;
  fail(node.origin, path, "expected true or false, found " + describe(node));
}

std::uint64_t NodeReader::unsigned_integer(const Tree& node, const std::string& path,
                                           std::string_view allowed) const {
  if (node.kind != Tree::Kind::kScalar) {
    fail(node.origin, path, "expected an integer, found " + describe(node), allowed);
  }
  std::string_view text = trim(node.scalar);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ptr != end || ec == std::errc::invalid_argument) {
    fail(node.origin, path, "expected an integer, found " + describe(node), allowed);
  }
  if (ec == std::errc::result_out_of_range) {
    fail(node.origin, path, describe(node) + " is out of range", allowed);
  }
  return value;
}

const std::string& NodeReader::name_in(const Tree& n, const std::string& path,
                                       std::string_view what, std::string_view a_what,
                                       Keys allowed) const {
  if (n.kind != Tree::Kind::kScalar) {
    fail(n.origin, path, "expected the name of " + std::string(a_what) + ", found " + describe(n),
         listed(allowed));
  }
  if (std::find(allowed.begin(), allowed.end(), n.scalar) == allowed.end()) {
    const std::string_view best = closest(n.scalar, allowed);
    fail(n.origin, path,
         "unknown " + std::string(what) + " '" + n.scalar + "'" +
             (best.empty() ? "" : " (did you mean '" + std::string(best) + "'?)"),
         listed(allowed));
  }
  return n.scalar;
}

void NodeReader::expect_section(const Tree& node, std::string_view path) const {
  if (node.kind != Tree::Kind::kMap && node.kind != Tree::Kind::kNull) {
    fail(node.origin, path, "expected a map, found " + describe(node));
  }
}

void NodeReader::check_keys(const Tree& node, std::string_view path, Keys allowed) const {
  expect_section(node, path);
  for (const Key& key : node.keys) {
    if (std::find(allowed.begin(), allowed.end(), key.name) == allowed.end()) {
      fail(key.origin, join(path, key.name), "unknown key" + suggestion(key.name, allowed));
    }
  }
}

}  // namespace rovsmc::detail
