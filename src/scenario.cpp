#include "rovsmc/scenario.hpp"

#include "rovsmc/csv_log.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <system_error>
#include <utility>

#include "number_text.hpp"
#include "rovsmc/sensor.hpp"

namespace rovsmc {

namespace {

// The text of scenarios/paper.yaml, byte for byte (tests/test_scenario.cpp compares them).
constexpr std::string_view kPaperYaml =
    R"yaml(# The simulation study of Section IV of Wang, Gu, Gao and Zhu, "Multivariable output feedback
# adaptive terminal sliding mode control for underwater vehicles": the POLARIS ROV of Table I
# tracks eta_d = 0.1 sin(0.1 pi t) under the disturbance d = 0.1 sin(0.2 pi t), with a nominal
# model 20% smaller than the plant, for the three observer-controller pairs of Table II.
#
# This is also the built-in default scenario (compiled into src/scenario.cpp; keep the two
# identical, tests/test_scenario.cpp checks it). In a scenario file every key is optional and
# takes the value below, except `controllers`: a file's controllers map replaces this set.
# Per-DOF values (x, y, z, psi or u, v, w, r) are a number for all four or a list of four.
# Numbers may be fractions such as 9/7. Units are SI, angles in rad unless the key says deg.

simulation:
  duration: 50                      # [s]; not stated in the paper: 2.5 reference periods
  step: 0.0002                      # fixed RK4 step [s] (Section IV)
  log_interval: 0.001               # time between log rows [s], a multiple of step
  settling_time: 10                 # metrics after this time count as steady state [s]
  convergence_band: 0.01            # |eta - eta_d| band for the convergence time [m, rad]
  observer_convergence_band: 0.001  # |eta - eta_hat| band [m, rad]
  divergence_limit: 1.0e6           # a state component beyond this stops the run

vehicle:                            # Table I (POLARIS ROV), the true plant
  mass: 5.1                         # m [kg]
  weight: 50                        # W [N]
  buoyancy: 50.4                    # W_B [N]
  inertia_z: 0.9                    # I_z [kg m^2]
  added_mass:                       # [kg]; N_rdot [kg m^2]
    X_udot: -3.3
    Y_vdot: -4.3
    Z_wdot: -6.4
    N_rdot: -1.8
  linear_damping:                   # [kg/s]; N_r [kg m^2/(s rad)]
    X_u: -11.2
    Y_v: -13.5
    Z_w: -16.5
    N_r: -9.6
  quadratic_damping:                # X_u|u| ... [kg/m]; N_r|r| [kg m^2/rad^2]
    X_uu: -3.2
    Y_vv: -2.7
    Z_ww: -3.5
    N_rr: -1.3

thrusters:                          # eq. (7) and Table I
  angle_deg: 30                     # a, horizontal thrusters to the surge axis [deg]
  lever_arm: 0.1                    # L, yaw moment arm [m]
  max_forward: 1.6                  # tau_fmax [N]
  max_backward: -3.2                # tau_bmax [N]
  time_constant: 0.2                # propeller lag T_thr [s] (Section IV)
  saturate: true                    # clamp each command to [max_backward, max_forward]

# Section IV: the observer and the controller use every Table I parameter scaled by 0.8
# ("20% smaller than those used in ROV's model").
nominal_scale: 0.8
# Or give the model itself, for a model error that differs per parameter: a block
# `nominal_vehicle:` with the keys of `vehicle`, in absolute values (a missing key keeps its
# value in 0.8 x vehicle). nominal_scale must then be left at 0.8: it is not used.

# Section IV: eta_d = 0.1 sin(0.1 pi t) on all four DOF [m, rad].
# Each DOF: offset + amplitude sin(2 pi frequency_hz t + phase).
reference:
  amplitude: 0.1
  frequency_hz: 0.05
  phase: 0
  offset: 0

# Section IV: d = 0.1 sin(0.2 pi t) on all four DOF, earth-fixed [N, N m].
disturbance:
  amplitude: 0.1
  frequency_hz: 0.1
  phase: 0
  offset: 0

# Section IV: eta(0) = -0.2, nu(0) = 0, eta_hat(0) = 0, nu_hat(0) = -0.2.
initial:
  eta: -0.2
  nu: 0
  eta_hat: 0
  nu_hat: -0.2

# The measured position, what the observer gets instead of eta (docs/sensors.md). Section IV
# measures eta exactly: this ideal sensor changes nothing. Each sample is eta + bias + noise,
# rounded to a multiple of `quantization`, delivered `latency` after it is taken and held until
# the next delivery. Parsed and validated; the simulation does not use it yet.
sensor:
  noise_std: 0                      # white Gaussian noise per sample, std [m, rad]
  bias: 0                           # constant offset [m, rad]
  quantization: 0                   # resolution [m, rad]; 0: none
  rate_hz: 0                        # samples per second, 1 / (n step); 0: one every step
  latency: 0                        # from sampling to delivery [s], a multiple of step
  seed: 1                           # of the noise: an integer in [0, 2^64 - 1]

# Table II. Each controller takes its missing keys from `preset: antsmc | ntsmc | smc`, which
# defaults to the controller's name. A gain (observer.gamma2, law.gain) is a number or list
# (fixed), or {adaptive: true, rate: p, leakage: eps, initial: k(0)}: k_dot = p (-eps k + |s|).
# A controller runs continuously, as in the paper, unless it has `rate_hz: R` (sampled at R Hz,
# its command held between samples; optional `substeps: N` and `integrator: rk4 | euler`, see
# docs/kernel.md).
controllers:
  antsmc:                           # ASMO (eq. 36) + adaptive NTSMC law (eqs. 37-41)
    observer:
      gamma1: 8
      filter_time_constant: 0.005   # equivalent-injection low-pass T_f [s], not in the paper
      gamma2: {adaptive: true, rate: 9, leakage: 0.05, initial: 0}  # p0, eps0, gamma2_hat(0)
    law:
      alpha: 9/7
      beta: 1
      k1: 1
      k2: 1
      phi: 3/7
      boundary_layer: 0             # Delta of eq. (65); 0 switches with sgn(s)
      gain: {adaptive: true, rate: 9, leakage: 0.05, initial: 0}    # p, eps, K_hat(0)
  ntsmc:                            # SMO (eq. 62) + NTSMC (eq. 63)
    observer:
      gamma1: 8
      gamma2: 3
      filter_time_constant: 0.005
    law:
      alpha: 9/7
      beta: 1
      k1: 0
      k2: 0
      gain: 3                       # K
      boundary_layer: 0
  smc:                              # SMO (eq. 62) + SMC (eq. 64)
    observer:
      gamma1: 8
      gamma2: 3
      filter_time_constant: 0.005
    law:
      alpha: 1
      beta: 1
      k1: 0
      k2: 0
      gain: 3
      boundary_layer: 0
)yaml";

// Error locations fall back to this name for values of the built-in default.
constexpr std::string_view kDefaultSource = "<default scenario>";

// ---------------------------------------------------------------------------------------------
// A YAML document as a tree whose every node remembers where it came from: a line and column
// of the file, an override (`--set ...`), or the built-in default. Overrides edit this tree,
// so every error can name the text the user has to change.

struct Origin {
  enum class Kind { kFile, kOverride, kDefault };
  Kind kind = Kind::kDefault;
  int line = 0;               // 1-based, kFile only
  int column = 0;             // 1-based, kFile only
  std::string override_text;  // the whole `KEY=VALUE`, kOverride only
};

struct Key {
  std::string name;
  Origin origin;
};

struct Tree {
  enum class Kind { kNull, kScalar, kList, kMap };
  Kind kind = Kind::kNull;
  Origin origin;
  std::string scalar;          // kScalar
  std::vector<Key> keys;       // kMap, parallel to `children`
  std::vector<Tree> children;  // kList items or kMap values

  const Tree* find(std::string_view key) const {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i].name == key) return &children[i];
    }
    return nullptr;
  }
  Tree* find(std::string_view key) {
    return const_cast<Tree*>(static_cast<const Tree&>(*this).find(key));
  }
};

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
                    std::string_view allowed = {}) {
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
                       std::string_view problem, std::string_view allowed = {}) {
  throw ScenarioError(message(location(at, source), path, problem, allowed));
}

// How the nodes of one converted document get their origins.
struct OriginSource {
  Origin::Kind kind;
  std::string_view source;         // for error messages while converting
  std::string_view override_text;  // kOverride

  Origin at(const YAML::Mark& mark, const Origin& fallback) const {
    Origin o;
    o.kind = kind;
    if (kind == Origin::Kind::kFile) {
      if (mark.is_null() || mark.line < 0) return fallback;
      o.line = mark.line + 1;
      o.column = mark.column + 1;
    } else if (kind == Origin::Kind::kOverride) {
      o.override_text = std::string(override_text);
    }
    return o;
  }
};

// What one document may hold. A scenario is a few hundred values at most five levels deep;
// the limits keep a hostile file from exhausting the stack (nesting) or memory (aliases, which
// the conversion below expands: a few lines of `&a [*b, *b, ...]` make an exponential tree).
struct DocumentBudget {
  int depth = 0;
  std::size_t nodes = 0;
};

Tree convert(const YAML::Node& node, const OriginSource& from, const Origin& fallback,
             const std::string& path, DocumentBudget& budget) {
  Tree tree;
  tree.origin = from.at(node.Mark(), fallback);
  if (++budget.nodes > kMaxScenarioValues) {
    fail(tree.origin, from.source, path,
         "more than " + std::to_string(kMaxScenarioValues) +
             " values (counting each use of a YAML alias)",
         "at most " + std::to_string(kMaxScenarioValues) + " values in a scenario");
  }
  if (node.IsSequence() || node.IsMap()) {
    if (budget.depth >= kMaxScenarioNesting) {
      fail(tree.origin, from.source, path,
           "nested more than " + std::to_string(kMaxScenarioNesting) + " levels deep",
           "at most " + std::to_string(kMaxScenarioNesting) + " levels of lists and maps");
    }
  }
  struct Level {
    int& depth;
    explicit Level(int& d) : depth(++d) {}
    ~Level() { --depth; }
  } level(budget.depth);
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      tree.kind = Tree::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      tree.kind = Tree::Kind::kScalar;
      tree.scalar = node.Scalar();
      break;
    case YAML::NodeType::Sequence: {
      tree.kind = Tree::Kind::kList;
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        tree.children.push_back(
            convert(item, from, tree.origin, path + "[" + std::to_string(i++) + "]", budget));
      }
      break;
    }
    case YAML::NodeType::Map:
      tree.kind = Tree::Kind::kMap;
      for (const auto& entry : node) {
        Key key{"", from.at(entry.first.Mark(), tree.origin)};
        if (!entry.first.IsScalar()) {
          Tree found;
          found.kind = entry.first.IsNull()       ? Tree::Kind::kNull
                       : entry.first.IsSequence() ? Tree::Kind::kList
                                                  : Tree::Kind::kMap;
          fail(key.origin, from.source, path,
               "expected a key (a plain name), found " + describe(found));
        }
        key.name = entry.first.Scalar();
        const std::string key_path = join(path, key.name);
        if (tree.find(key.name) != nullptr) {
          std::string first;
          for (const Key& k : tree.keys) {
            if (k.name == key.name && k.origin.kind == Origin::Kind::kFile) {
              first = " (first given at line " + std::to_string(k.origin.line) + ")";
            }
          }
          fail(key.origin, from.source, key_path, "duplicate key" + first);
        }
        // An empty value (`key:`) is marked at the next token; point at its key instead.
        Tree value = convert(entry.second, from, key.origin, key_path, budget);
        if (value.kind == Tree::Kind::kNull) value.origin = key.origin;
        tree.keys.push_back(std::move(key));
        tree.children.push_back(std::move(value));
      }
      break;
  }
  return tree;
}

[[noreturn]] void fail_too_large(std::string_view what, std::size_t bytes) {
  throw ScenarioError(message(what, "",
                              "is " + std::to_string(bytes) + " bytes; a scenario is a few KiB",
                              "at most " + std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)"));
}

// Counts the documents of a stream (and where each starts) without building them.
class DocumentCounter final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// YAML::LoadAll, bounded. yaml-cpp 0.7 never finishes some invalid streams: after a stray
// ',' HandleNextDocument() returns one more empty document forever, allocating as it goes
// (jbeder/yaml-cpp#1040, fixed upstream after 0.8.0 by #1319; found here by
// fuzz_scenario_yaml, tests/fuzz_regressions/). So the documents are counted first, at most
// kMaxDocuments, and only the first is built.
constexpr int kMaxDocuments = 16;

struct Documents {
  int count = 0;
  YAML::Node first;   // when count >= 1
  YAML::Mark second;  // where the second one starts, when count >= 2
};

Documents load_documents(std::string_view text, std::string_view source) {
  const std::string copy(text);
  std::istringstream in(copy);
  YAML::Parser parser(in);
  DocumentCounter counter;
  Documents out;
  while (out.count <= kMaxDocuments && parser.HandleNextDocument(counter)) ++out.count;
  if (out.count > kMaxDocuments) {
    throw ScenarioError(message(source, "",
                                "invalid YAML: the parser finds no end to it (more than " +
                                    std::to_string(kMaxDocuments) +
                                    " documents; a stray ',' outside [ ] or { } does this)"));
  }
  if (out.count >= 1) out.first = YAML::Load(copy);
  if (out.count >= 2) out.second = counter.starts[1];
  return out;
}

Tree load_tree(std::string_view text, std::string_view source, Origin::Kind kind) {
  if (text.size() > kMaxScenarioBytes) fail_too_large(source, text.size());
  Documents documents;
  try {
    documents = load_documents(text, source);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard (0.7: about 1000 levels) stops its recursive parser.
    std::string where(source);
    if (!e.mark.is_null()) {
      where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    }
    throw ScenarioError(
        message(where, "", "nested too deeply for the YAML parser",
                "at most " + std::to_string(kMaxScenarioNesting) + " levels of lists and maps"));
  } catch (const YAML::Exception& e) {
    std::string where(source);
    if (!e.mark.is_null()) {
      const std::string line = std::to_string(e.mark.line + 1);
      const std::string column = std::to_string(e.mark.column + 1);
      where += ":" + line + ":" + column;
      throw ScenarioError(
          message(where, "", "invalid YAML at line " + line + ", column " + column + ": " + e.msg));
    }
    throw ScenarioError(message(where, "", "invalid YAML: " + e.msg));
  }
  const OriginSource from{kind, source, {}};
  Origin top;
  top.kind = kind;
  if (kind == Origin::Kind::kFile) top.line = top.column = 1;
  if (documents.count == 0) return Tree{Tree::Kind::kNull, top, {}, {}, {}};
  if (documents.count > 1) {
    fail(from.at(documents.second, top), source, "",
         "a scenario is one YAML document, found " + std::to_string(documents.count));
  }
  DocumentBudget budget;
  Tree root = convert(documents.first, from, top, "", budget);
  if (root.kind != Tree::Kind::kMap && root.kind != Tree::Kind::kNull) {
    fail(root.origin, source, "",
         "expected a map of sections (simulation, vehicle, thrusters, ...), found " +
             describe(root));
  }
  return root;
}

// ---------------------------------------------------------------------------------------------
// Numbers: YAML decimals or a fraction a/b, always finite.

enum class NumberStatus { kOk, kNotANumber, kNonFinite, kOutOfRange, kZeroDivisor };

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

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

using Keys = std::span<const std::string_view>;
constexpr std::array<std::string_view, 3> kPresets = {"antsmc", "ntsmc", "smc"};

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
std::optional<std::string_view> closest(std::string_view key, Keys allowed) {
  std::optional<std::string_view> best;
  std::size_t best_distance = 0;
  for (std::string_view candidate : allowed) {
    const std::size_t d = edit_distance(key, candidate);
    const std::size_t longest = std::max(key.size(), candidate.size());
    const std::size_t threshold = longest <= 4 ? 1 : (longest <= 12 ? 2 : 3);
    const bool prefix = key.size() >= 3 && candidate.substr(0, key.size()) == key;
    if ((d <= threshold || prefix) && (!best || d < best_distance)) {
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
  if (const auto best = closest(key, allowed))
    return "; did you mean '" + std::string(*best) + "'?";
  return "; allowed: " + listed(allowed);
}

bool valid_controller_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// ---------------------------------------------------------------------------------------------
// Allowed ranges. `allowed` is the message text, `{}` standing for the key's name.

struct Rule {
  bool (*accepts)(double);
  std::string_view allowed;
};

constexpr Rule kAnyFinite{[](double) { return true; }, ""};
constexpr Rule kPositive{[](double v) { return v > 0.0; }, "{} > 0"};
constexpr Rule kNonNegative{[](double v) { return v >= 0.0; }, "{} >= 0"};
constexpr Rule kNegative{[](double v) { return v < 0.0; }, "{} < 0"};
constexpr Rule kDamping{[](double v) { return v <= 0.0; },
                        "{} <= 0 (D(nu) is minus the damping derivatives and must be >= 0: "
                        "water dissipates energy, Property 1)"};
constexpr Rule kAlpha{[](double v) { return v == 1.0 || (v > 1.0 && v < 2.0); },
                      "1 (SMC) or 1 < alpha < 2 (a terminal surface needs alpha inside (1, 2))"};
constexpr Rule kPhi{[](double v) { return v > 0.0 && v < 1.0; }, "0 < phi < 1"};
constexpr Rule kSubsteps{[](double v) { return v >= 1.0 && v <= 100000.0 && v == std::floor(v); },
                         "an integer, 1 <= substeps <= 100000"};
constexpr Rule kAngle{[](double v) { return v > 0.0 && v < 90.0; }, "0 < angle_deg < 90"};

// The key's own name in a path: "controllers.antsmc.law.alpha[2]" -> "alpha".
std::string_view leaf(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  if (dot != std::string_view::npos) path.remove_prefix(dot + 1);
  const std::size_t bracket = path.find('[');
  if (bracket != std::string_view::npos) path = path.substr(0, bracket);
  return path;
}

std::string allowed_text(const Rule& rule, std::string_view path) {
  std::string out(rule.allowed);
  const std::size_t brace = out.find("{}");
  if (brace != std::string::npos) out.replace(brace, 2, leaf(path));
  return out;
}

// ---------------------------------------------------------------------------------------------
// The schema.

constexpr std::array<std::string_view, 10> kTopKeys = {
    "simulation", "vehicle",     "thrusters", "nominal_scale", "nominal_vehicle",
    "reference",  "disturbance", "initial",   "sensor",        "controllers"};
constexpr std::array<std::string_view, 7> kSimulationKeys = {
    "duration",         "step",
    "log_interval",     "settling_time",
    "convergence_band", "observer_convergence_band",
    "divergence_limit"};
constexpr std::array<std::string_view, 7> kVehicleKeys = {
    "mass", "weight", "buoyancy", "inertia_z", "added_mass", "linear_damping", "quadratic_damping"};
constexpr std::array<std::string_view, 4> kAddedMassKeys = {"X_udot", "Y_vdot", "Z_wdot", "N_rdot"};
constexpr std::array<std::string_view, 4> kLinearDampingKeys = {"X_u", "Y_v", "Z_w", "N_r"};
constexpr std::array<std::string_view, 4> kQuadraticDampingKeys = {"X_uu", "Y_vv", "Z_ww", "N_rr"};
constexpr std::array<std::string_view, 6> kThrusterKeys = {
    "angle_deg", "lever_arm", "max_forward", "max_backward", "time_constant", "saturate"};
constexpr std::array<std::string_view, 4> kSineKeys = {"amplitude", "frequency_hz", "phase",
                                                       "offset"};
constexpr std::array<std::string_view, 4> kInitialKeys = {"eta", "nu", "eta_hat", "nu_hat"};
constexpr std::array<std::string_view, 6> kSensorKeys = {"noise_std", "bias",    "quantization",
                                                         "rate_hz",   "latency", "seed"};
constexpr std::array<std::string_view, 6> kControllerKeys = {"preset",  "observer", "law",
                                                             "rate_hz", "substeps", "integrator"};
constexpr std::array<std::string_view, 2> kIntegrators = {"rk4", "euler"};
constexpr std::array<std::string_view, 3> kObserverKeys = {"gamma1", "gamma2",
                                                           "filter_time_constant"};
constexpr std::array<std::string_view, 7> kLawKeys = {"alpha", "beta",           "k1",  "k2",
                                                      "phi",   "boundary_layer", "gain"};
constexpr std::array<std::string_view, 5> kGainKeys = {"adaptive", "rate", "leakage", "initial",
                                                       "value"};

// Reads a tree on top of the default scenario, checking every value as it goes and the
// relations between values at the end.
class Reader {
 public:
  Reader(std::string_view source, const WorkLimits& limits) : source_(source), limits_(limits) {}

  Scenario scenario(const Tree& root);

 private:
  [[noreturn]] void fail(const Origin& at, std::string_view path, std::string_view problem,
                         std::string_view allowed = {}) const {
    rovsmc::fail(at, source_, path, problem, allowed);
  }

  // For a relation between values: locates the error at the first of `paths` the user gave
  // (a file line or an override); else at the source as a whole.
  [[noreturn]] void fail_relation(std::initializer_list<std::string_view> paths,
                                  std::string_view path, std::string_view problem,
                                  std::string_view allowed) const {
    for (std::string_view p : paths) {
      const auto it = origins_.find(p);
      if (it != origins_.end() && it->second.kind != Origin::Kind::kDefault) {
        fail(it->second, path, problem, allowed);
      }
    }
    fail(Origin{}, path, problem, allowed);
  }

  // A scalar that must be one of `allowed`, the names of a `what` ("preset"; `a_what`:
  // "a preset"); fails with the closest allowed name otherwise.
  const std::string& name_in(const Tree& n, const std::string& path, std::string_view what,
                             std::string_view a_what, Keys allowed) const {
    if (n.kind != Tree::Kind::kScalar) {
      fail(n.origin, path, "expected the name of " + std::string(a_what) + ", found " + describe(n),
           listed(allowed));
    }
    if (std::find(allowed.begin(), allowed.end(), n.scalar) == allowed.end()) {
      const auto best = closest(n.scalar, allowed);
      fail(n.origin, path,
           "unknown " + std::string(what) + " '" + n.scalar + "'" +
               (best ? " (did you mean '" + std::string(*best) + "'?)" : ""),
           listed(allowed));
    }
    return n.scalar;
  }

  // A section: a map, or null for an empty one.
  void expect_section(const Tree& node, std::string_view path) const {
    if (node.kind != Tree::Kind::kMap && node.kind != Tree::Kind::kNull) {
      fail(node.origin, path, "expected a map, found " + describe(node));
    }
  }

  void check_keys(const Tree& node, std::string_view path, Keys allowed) const {
    expect_section(node, path);
    for (const Key& key : node.keys) {
      if (std::find(allowed.begin(), allowed.end(), key.name) == allowed.end()) {
        fail(key.origin, join(path, key.name), "unknown key" + suggestion(key.name, allowed));
      }
    }
  }

  std::string shown(const Tree& node, double value) const {
    if (node.scalar.find('/') != std::string::npos) {
      return std::string(trim(node.scalar)) + " = " + number_text(value);
    }
    return number_text(value);
  }

  double number(const Tree& node, const std::string& path, const Rule& rule) const {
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

  Vec4 vec4(const Tree& node, const std::string& path, const Rule& rule) const {
    if (node.kind == Tree::Kind::kScalar) return Vec4::Constant(number(node, path, rule));
    if (node.kind != Tree::Kind::kList || node.children.size() != kDof) {
      fail(node.origin, path,
           "expected a number or a list of 4 numbers (one per DOF), found " + describe(node));
    }
    Vec4 v;
    for (int i = 0; i < kDof; ++i) {
      v[i] = number(node.children[static_cast<std::size_t>(i)],
                    path + "[" + std::to_string(i) + "]", rule);
    }
    return v;
  }

  bool boolean(const Tree& node, const std::string& path) const {
    if (node.kind == Tree::Kind::kScalar && node.scalar == "true") return true;
    if (node.kind == Tree::Kind::kScalar && node.scalar == "false") return false;
    fail(node.origin, path, "expected true or false, found " + describe(node));
  }

  // Reads map[key] into `out` when present; `out` keeps its value otherwise.
  void read(const Tree& map, std::string_view key, std::string_view parent, double& out,
            const Rule& rule) {
    if (const Tree* node = map.find(key)) {
      const std::string path = join(parent, key);
      out = number(*node, path, rule);
      origins_[path] = node->origin;
    }
  }
  void read(const Tree& map, std::string_view key, std::string_view parent, Vec4& out,
            const Rule& rule) {
    if (const Tree* node = map.find(key)) out = vec4(*node, join(parent, key), rule);
  }
  void read(const Tree& map, std::string_view key, std::string_view parent, bool& out) {
    if (const Tree* node = map.find(key)) out = boolean(*node, join(parent, key));
  }

  void read_simulation(const Tree& node, SimulationSettings& s);
  void read_vehicle(const Tree& node, std::string_view path, VehicleParameters& p);
  void read_nominal_vehicle(const Tree& root, const Tree& node, ClosedLoopParameters& loop);
  void read_derivatives(const Tree& parent, std::string_view key, std::string_view path, Keys names,
                        const Rule& rule, Derivatives4& d);
  void read_thrusters(const Tree& node, ThrusterParameters& t);
  void read_sine(const Tree& node, std::string_view path, SineParameters& s);
  void read_initial(const Tree& node, InitialConditions& s);
  void read_sensor(const Tree& node, SensorParameters& s);
  std::uint64_t unsigned_integer(const Tree& node, const std::string& path) const;
  std::vector<NamedController> read_controllers(const Tree& node);
  NamedController read_controller(const Key& key, const Tree& node);
  GainLaw read_gain(const Tree* node, const std::string& path,
                    const std::function<const GainLaw&(std::string_view)>& base);

  void check_simulation(const SimulationSettings& s) const;
  void check_multiple(std::string_view path, double value, double step) const;
  void check_vehicle(const ClosedLoopParameters& loop) const;
  void check_time_constants(const Scenario& s) const;
  void check_sensor(const Scenario& s) const;
  void check_sampling(const Scenario& s) const;

  std::string_view source_;
  WorkLimits limits_;
  // Where each scalar that takes part in a relation came from, by key path.
  std::map<std::string, Origin, std::less<>> origins_;
};

Scenario Reader::scenario(const Tree& root) {
  Scenario s = default_scenario();
  check_keys(root, "", kTopKeys);
  if (const Tree* n = root.find("simulation")) read_simulation(*n, s.simulation);
  if (const Tree* n = root.find("vehicle")) read_vehicle(*n, "vehicle", s.loop.plant);
  if (const Tree* n = root.find("thrusters")) read_thrusters(*n, s.loop.thrusters);
  read(root, "nominal_scale", "", s.loop.nominal_scale, kPositive);
  if (const Tree* n = root.find("nominal_vehicle")) read_nominal_vehicle(root, *n, s.loop);
  if (const Tree* n = root.find("reference")) read_sine(*n, "reference", s.loop.reference);
  if (const Tree* n = root.find("disturbance")) read_sine(*n, "disturbance", s.loop.disturbance);
  if (const Tree* n = root.find("initial")) read_initial(*n, s.initial);
  if (const Tree* n = root.find("sensor")) read_sensor(*n, s.loop.sensor);
  if (const Tree* n = root.find("controllers")) s.controllers = read_controllers(*n);

  check_simulation(s.simulation);
  check_vehicle(s.loop);
  check_time_constants(s);
  check_sensor(s);
  check_sampling(s);
  return s;
}

void Reader::read_simulation(const Tree& node, SimulationSettings& s) {
  constexpr std::string_view p = "simulation";
  check_keys(node, p, kSimulationKeys);
  read(node, "duration", p, s.duration, kPositive);
  read(node, "step", p, s.step, kPositive);
  read(node, "log_interval", p, s.log_interval, kPositive);
  read(node, "settling_time", p, s.settling_time, kNonNegative);
  read(node, "convergence_band", p, s.convergence_band, kPositive);
  read(node, "observer_convergence_band", p, s.observer_convergence_band, kPositive);
  read(node, "divergence_limit", p, s.divergence_limit, kPositive);
}

void Reader::read_derivatives(const Tree& parent, std::string_view key, std::string_view path,
                              Keys names, const Rule& rule, Derivatives4& d) {
  const Tree* node = parent.find(key);
  if (node == nullptr) return;
  const std::string p = join(path, key);
  check_keys(*node, p, names);
  double* fields[kDof] = {&d.surge, &d.sway, &d.heave, &d.yaw};
  int i = 0;
  for (std::string_view name : names) read(*node, name, p, *fields[i++], rule);
}

// The plant (`vehicle`) and the nominal model (`nominal_vehicle`) take the same keys and ranges.
void Reader::read_vehicle(const Tree& node, std::string_view p, VehicleParameters& v) {
  check_keys(node, p, kVehicleKeys);
  read(node, "mass", p, v.mass, kPositive);
  read(node, "weight", p, v.weight, kPositive);
  read(node, "buoyancy", p, v.buoyancy, kPositive);
  read(node, "inertia_z", p, v.inertia_z, kPositive);
  // Added mass may have either sign; only M = m - X_udot, ... > 0 matters (check_vehicle).
  read_derivatives(node, "added_mass", p, kAddedMassKeys, kAnyFinite, v.added_mass);
  read_derivatives(node, "linear_damping", p, kLinearDampingKeys, kDamping, v.linear_damping);
  read_derivatives(node, "quadratic_damping", p, kQuadraticDampingKeys, kDamping,
                   v.quadratic_damping);
}

// nominal_vehicle is the nominal model itself, in place of nominal_scale x vehicle. Its missing
// keys keep the values of that default nominal model (0.8 x the plant's), so that
// `--set nominal_vehicle.mass=4` changes one parameter of the model and nothing else. A
// nominal_scale other than the default would then mean nothing: it is rejected.
void Reader::read_nominal_vehicle(const Tree& root, const Tree& node, ClosedLoopParameters& loop) {
  const double default_scale = ClosedLoopParameters{}.nominal_scale;
  if (loop.nominal_scale != default_scale) {
    const auto key = std::find_if(root.keys.begin(), root.keys.end(),
                                  [](const Key& k) { return k.name == "nominal_vehicle"; });
    const std::string given = location(key->origin, source_);
    fail_relation({"nominal_scale"}, "nominal_scale",
                  number_text(loop.nominal_scale) + " conflicts with nominal_vehicle (given at " +
                      given +
                      "), which is the nominal model itself; remove nominal_scale (or set it to " +
                      number_text(default_scale) +
                      ") and give the model in nominal_vehicle, or remove nominal_vehicle",
                  "nominal_scale (model = nominal_scale x vehicle) or nominal_vehicle (the model's "
                  "own values), not both");
  }
  VehicleParameters nominal = scaled(loop.plant, loop.nominal_scale);
  read_vehicle(node, "nominal_vehicle", nominal);
  loop.nominal_vehicle = nominal;
}

void Reader::read_thrusters(const Tree& node, ThrusterParameters& t) {
  constexpr std::string_view p = "thrusters";
  check_keys(node, p, kThrusterKeys);
  read(node, "angle_deg", p, t.angle_deg, kAngle);
  read(node, "lever_arm", p, t.lever_arm, kPositive);
  read(node, "max_forward", p, t.max_forward, kPositive);
  read(node, "max_backward", p, t.max_backward, kNegative);
  read(node, "time_constant", p, t.time_constant, kPositive);
  read(node, "saturate", p, t.saturate);
}

void Reader::read_sine(const Tree& node, std::string_view p, SineParameters& s) {
  check_keys(node, p, kSineKeys);
  read(node, "amplitude", p, s.amplitude, kAnyFinite);
  read(node, "frequency_hz", p, s.frequency_hz, kNonNegative);
  read(node, "phase", p, s.phase, kAnyFinite);
  read(node, "offset", p, s.offset, kAnyFinite);
}

void Reader::read_initial(const Tree& node, InitialConditions& s) {
  constexpr std::string_view p = "initial";
  check_keys(node, p, kInitialKeys);
  read(node, "eta", p, s.eta, kAnyFinite);
  read(node, "nu", p, s.nu, kAnyFinite);
  read(node, "eta_hat", p, s.eta_hat, kAnyFinite);
  read(node, "nu_hat", p, s.nu_hat, kAnyFinite);
}

void Reader::read_sensor(const Tree& node, SensorParameters& s) {
  constexpr std::string_view p = "sensor";
  check_keys(node, p, kSensorKeys);
  read(node, "noise_std", p, s.noise_std, kNonNegative);
  read(node, "bias", p, s.bias, kAnyFinite);
  read(node, "quantization", p, s.quantization, kNonNegative);
  read(node, "rate_hz", p, s.rate_hz, kNonNegative);
  read(node, "latency", p, s.latency, kNonNegative);
  if (const Tree* n = node.find("seed")) s.seed = unsigned_integer(*n, join(p, "seed"));
}

// A whole number in [0, 2^64 - 1], written in decimal digits.
std::uint64_t Reader::unsigned_integer(const Tree& node, const std::string& path) const {
  constexpr std::string_view kAllowed = "an integer 0 <= seed <= 18446744073709551615";
  if (node.kind != Tree::Kind::kScalar) {
    fail(node.origin, path, "expected an integer, found " + describe(node), kAllowed);
  }
  std::string_view text = trim(node.scalar);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ptr != end || ec == std::errc::invalid_argument) {
    fail(node.origin, path, "expected an integer, found " + describe(node), kAllowed);
  }
  if (ec == std::errc::result_out_of_range) {
    fail(node.origin, path, describe(node) + " is out of range", kAllowed);
  }
  return value;
}

std::vector<NamedController> Reader::read_controllers(const Tree& node) {
  expect_section(node, "controllers");
  if (node.keys.empty()) {
    fail(node.origin, "controllers", "no controller given",
         "a map of one or more named controllers, e.g. {antsmc: {}, smc: {}}");
  }
  std::vector<NamedController> out;
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    out.push_back(read_controller(node.keys[i], node.children[i]));
  }
  return out;
}

NamedController Reader::read_controller(const Key& key, const Tree& node) {
  const std::string path = join("controllers", key.name);
  if (!valid_controller_name(key.name)) {
    fail(key.origin, path, "'" + key.name + "' is not a valid controller name",
         "letters, digits, '_' and '-' (the name becomes part of file names)");
  }
  check_keys(node, path, kControllerKeys);

  // Missing keys come from the preset: `preset:`, else the controller's own name. Without
  // one, every key must be given; the first missing one is reported.
  std::optional<ControllerParameters> base;
  if (const Tree* p = node.find("preset")) {
    base = preset(name_in(*p, path + ".preset", "preset", "a preset", kPresets));
  } else {
    base = preset(key.name);
  }
  const auto preset_for = [&](std::string_view missing) -> const ControllerParameters& {
    if (!base) {
      fail(key.origin, path,
           "'" + key.name + "' is not a preset name and has no 'preset' key, so " +
               std::string(missing) + " has no default",
           "preset: antsmc, ntsmc or smc (or give every observer and law key)");
    }
    return *base;
  };

  NamedController c;
  c.name = key.name;
  ObserverParameters& o = c.parameters.observer;
  ControlLawParameters& l = c.parameters.law;

  const Tree* observer = node.find("observer");
  const Tree* law = node.find("law");
  const Tree empty;
  const Tree& obs = observer ? *observer : empty;
  const Tree& lw = law ? *law : empty;
  const std::string op = path + ".observer";
  const std::string lp = path + ".law";
  if (observer) check_keys(obs, op, kObserverKeys);
  if (law) check_keys(lw, lp, kLawKeys);

  // Each field: the file's value, else the preset's.
  const auto observer_vec = [&](std::string_view name, const Rule& rule,
                                Vec4 ObserverParameters::*member) {
    if (const Tree* n = obs.find(name)) return vec4(*n, join(op, name), rule);
    return Vec4(preset_for(join("observer", name)).observer.*member);
  };
  const auto law_vec = [&](std::string_view name, const Rule& rule,
                           Vec4 ControlLawParameters::*member) {
    if (const Tree* n = lw.find(name)) return vec4(*n, join(lp, name), rule);
    return Vec4(preset_for(join("law", name)).law.*member);
  };

  o.gamma1 = observer_vec("gamma1", kPositive, &ObserverParameters::gamma1);
  if (const Tree* n = obs.find("filter_time_constant")) {
    const std::string p = op + ".filter_time_constant";
    o.filter_time_constant = number(*n, p, kPositive);
    origins_[p] = n->origin;
  } else {
    o.filter_time_constant =
        preset_for("observer.filter_time_constant").observer.filter_time_constant;
  }
  o.gamma2 = read_gain(
      obs.find("gamma2"), op + ".gamma2", [&](std::string_view missing) -> const GainLaw& {
        return preset_for("observer.gamma2" + std::string(missing)).observer.gamma2;
      });

  l.alpha = law_vec("alpha", kAlpha, &ControlLawParameters::alpha);
  l.beta = law_vec("beta", kPositive, &ControlLawParameters::beta);
  l.k1 = law_vec("k1", kNonNegative, &ControlLawParameters::k1);
  l.k2 = law_vec("k2", kNonNegative, &ControlLawParameters::k2);
  l.phi = law_vec("phi", kPhi, &ControlLawParameters::phi);
  l.boundary_layer = law_vec("boundary_layer", kNonNegative, &ControlLawParameters::boundary_layer);
  l.gain =
      read_gain(lw.find("gain"), lp + ".gain", [&](std::string_view missing) -> const GainLaw& {
        return preset_for("law.gain" + std::string(missing)).law.gain;
      });

  // Sampled-data controller (absent: continuous, as in the paper).
  read(node, "rate_hz", path, c.sampling.rate_hz, kPositive);
  if (const Tree* n = node.find("substeps")) {
    const std::string p = path + ".substeps";
    if (!node.find("rate_hz")) {
      fail(n->origin, p, "substeps is given without rate_hz (a continuous controller has none)",
           "substeps only with rate_hz");
    }
    c.sampling.substeps = static_cast<int>(number(*n, p, kSubsteps));
    origins_[p] = n->origin;
  }
  if (const Tree* n = node.find("integrator")) {
    const std::string p = path + ".integrator";
    if (!node.find("rate_hz")) {
      fail(n->origin, p, "integrator is given without rate_hz (a continuous controller has none)",
           "integrator only with rate_hz");
    }
    c.sampling.integrator =
        *integrator_named(name_in(*n, p, "integrator", "an integrator", kIntegrators));
  }
  return c;
}

// A switching gain: a number or 4-list (fixed), or a map. In a map, `adaptive` defaults to the
// preset's; an adaptive gain needs rate and leakage (from the map, or the preset's when the
// preset's gain is adaptive too) and starts at `initial` (else the preset's adaptive initial
// value, else 0 as in Table II); a fixed gain stays at `value` or `initial` (else the preset's
// initial value), and ignores rate and leakage. `given` is null when the key is missing.
GainLaw Reader::read_gain(const Tree* given, const std::string& path,
                          const std::function<const GainLaw&(std::string_view)>& base) {
  if (given == nullptr) return base("");
  const Tree& node = *given;
  if (node.kind == Tree::Kind::kScalar || node.kind == Tree::Kind::kList) {
    return GainLaw::fixed(vec4(node, path, kNonNegative));
  }
  if (node.kind != Tree::Kind::kMap) {
    fail(node.origin, path,
         "expected a fixed gain (a number or a list of 4) or a map {adaptive, rate, leakage, "
         "initial}, found " +
             describe(node));
  }
  check_keys(node, path, kGainKeys);
  const Tree* adaptive_node = node.find("adaptive");
  const bool adaptive =
      adaptive_node ? boolean(*adaptive_node, path + ".adaptive") : base(".adaptive").adaptive;
  const Tree* value = node.find("value");
  const Tree* initial = node.find("initial");
  const Tree* rate = node.find("rate");
  const Tree* leakage = node.find("leakage");
  if (!adaptive) {
    if (value && initial) {
      fail(value->origin, path + ".value", "a fixed gain takes 'value' or 'initial', not both");
    }
    // Rate and leakage do not apply to a fixed gain (adaptive: false switches adaptation off);
    // they must still be well formed.
    if (rate) vec4(*rate, path + ".rate", kAnyFinite);
    if (leakage) vec4(*leakage, path + ".leakage", kAnyFinite);
    if (value) return GainLaw::fixed(vec4(*value, path + ".value", kNonNegative));
    if (initial) return GainLaw::fixed(vec4(*initial, path + ".initial", kNonNegative));
    return GainLaw::fixed(base(".value").initial);
  }
  if (value) {
    fail(value->origin, path + ".value",
         "'value' is for a fixed gain; an adaptive gain starts at 'initial'");
  }
  const auto adaptive_base = [&](std::string_view key) -> const GainLaw* {
    const GainLaw& b = base("." + std::string(key));
    return b.adaptive ? &b : nullptr;
  };
  const auto required = [&](const Tree* n, std::string_view key, const Rule& rule) -> Vec4 {
    if (n) return vec4(*n, path + "." + std::string(key), rule);
    if (const GainLaw* b = adaptive_base(key)) return key == "rate" ? b->rate : b->leakage;
    fail(node.origin, path,
         "missing key '" + std::string(key) + "' (the preset's gain is fixed, so an adaptive " +
             "gain needs rate and leakage)",
         "rate > 0 and leakage > 0");
  };
  const Vec4 r = required(rate, "rate", kPositive);
  const Vec4 eps = required(leakage, "leakage", kPositive);
  Vec4 k0 = Vec4::Zero();
  if (initial) {
    k0 = vec4(*initial, path + ".initial", kNonNegative);
  } else if (const GainLaw* b = adaptive_base("initial")) {
    k0 = b->initial;
  }
  return GainLaw::adapted(r, eps, k0);
}

void Reader::check_simulation(const SimulationSettings& s) const {
  if (s.step > s.duration) {
    fail_relation(
        {"simulation.step", "simulation.duration"}, "simulation.step",
        number_text(s.step) + " is longer than simulation.duration = " + number_text(s.duration),
        "0 < step <= duration");
  }
  // Steps are counted in int64 and times computed as k h: keep k exact in a double.
  constexpr double kMaxSteps = 9007199254740992.0;  // 2^53
  if (s.duration / s.step > kMaxSteps) {
    fail_relation({"simulation.step", "simulation.duration"}, "simulation.step",
                  number_text(s.step) + " makes " + rounded(s.duration / s.step) +
                      " steps of simulation.duration = " + number_text(s.duration),
                  "at most 2^53 steps");
  }
  check_multiple("simulation.duration", s.duration, s.step);
  // Work: refused before it starts, so a mistyped step or duration costs nothing.
  const double steps = std::round(s.duration / s.step);
  if (steps > limits_.max_steps) {
    fail_relation(
        {"simulation.step", "simulation.duration"}, "simulation.step",
        number_text(s.step) + " makes " + rounded(steps) +
            " RK4 steps per controller of simulation.duration = " + number_text(s.duration),
        "at most " + rounded(limits_.max_steps) +
            " steps per run: increase simulation.step or shorten "
            "simulation.duration (--force lifts this limit)");
  }
  if (s.log_interval < s.step) {
    fail_relation(
        {"simulation.log_interval", "simulation.step"}, "simulation.log_interval",
        number_text(s.log_interval) + " is shorter than simulation.step = " + number_text(s.step),
        "step <= log_interval <= duration");
  }
  if (s.log_interval > s.duration) {
    fail_relation({"simulation.log_interval", "simulation.duration"}, "simulation.log_interval",
                  number_text(s.log_interval) +
                      " is longer than simulation.duration = " + number_text(s.duration),
                  "step <= log_interval <= duration");
  }
  check_multiple("simulation.log_interval", s.log_interval, s.step);
  if (const double bytes = estimated_csv_bytes(s); bytes > limits_.max_csv_bytes) {
    const double rows = std::floor(steps / std::round(s.log_interval / s.step)) + 1.0;
    fail_relation({"simulation.log_interval", "simulation.duration", "simulation.step"},
                  "simulation.log_interval",
                  number_text(s.log_interval) + " logs " + rounded(rows) +
                      " rows per controller of simulation.duration = " + number_text(s.duration) +
                      ", a CSV of about " + bytes_text(bytes),
                  "at most " + bytes_text(limits_.max_csv_bytes) +
                      " of CSV per controller: increase simulation.log_interval or shorten "
                      "simulation.duration (--force lifts this limit)");
  }
  if (s.settling_time >= s.duration) {
    fail_relation({"simulation.settling_time", "simulation.duration"}, "simulation.settling_time",
                  number_text(s.settling_time) + " is not before the end of the run " +
                      "(simulation.duration = " + number_text(s.duration) + ")",
                  "0 <= settling_time < duration");
  }
}

// value = k step for an integer k, within a relative 1e-9 (the run has k steps of `step`).
void Reader::check_multiple(std::string_view path, double value, double step) const {
  const double n = value / step;
  if (std::abs(n - std::round(n)) <= 1e-9 * n) return;
  const double below = std::floor(n) * step;
  const double above = std::ceil(n) * step;
  std::string examples = below > 0.0 ? rounded(below) + " or " + rounded(above) : rounded(above);
  fail_relation({path, "simulation.step"}, path,
                number_text(value) + " is not an integer multiple of simulation.step = " +
                    number_text(step) + " (" + rounded(n) + " steps)",
                "an integer multiple of step (relative tolerance 1e-9), e.g. " + examples);
}

// M = diag(m - X_udot, m - Y_vdot, m - Z_wdot, I_z - N_rdot) must be positive definite, for
// the plant and for the nominal model the observer and the controller invert.
void Reader::check_vehicle(const ClosedLoopParameters& loop) const {
  struct Term {
    std::string_view added;
    std::string_view rigid;
    std::string_view formula;
  };
  constexpr Term kTerms[kDof] = {{"X_udot", "mass", "m - X_udot"},
                                 {"Y_vdot", "mass", "m - Y_vdot"},
                                 {"Z_wdot", "mass", "m - Z_wdot"},
                                 {"N_rdot", "inertia_z", "I_z - N_rdot"}};
  const VehicleParameters nominal = nominal_parameters(loop);
  // nominal_scale x plant can overflow a parameter that is finite in the plant (a nominal
  // block's values are read as finite numbers).
  const bool nominal_finite = std::isfinite(nominal.mass) && std::isfinite(nominal.weight) &&
                              std::isfinite(nominal.buoyancy) && std::isfinite(nominal.inertia_z) &&
                              nominal.added_mass.vec().allFinite() &&
                              nominal.linear_damping.vec().allFinite() &&
                              nominal.quadratic_damping.vec().allFinite();
  if (!nominal_finite) {
    fail_relation({"nominal_scale"}, "nominal_scale",
                  number_text(loop.nominal_scale) +
                      " makes a parameter of the nominal model nominal_scale x vehicle infinite",
                  "nominal_scale x every vehicle parameter finite (|value| <= 1.8e308)");
  }
  const Vec4 plant_inertia = VehicleModel(loop.plant).inertia();
  const Vec4 nominal_inertia = VehicleModel(nominal).inertia();
  const Vec4 plant_added = loop.plant.added_mass.vec();
  const Vec4 nominal_added = nominal.added_mass.vec();
  for (int i = 0; i < kDof; ++i) {
    const Term& t = kTerms[i];
    const std::string added_path = "vehicle.added_mass." + std::string(t.added);
    const std::string rigid_path = "vehicle." + std::string(t.rigid);
    const std::string allowed = std::string(t.added) + " < " + std::string(t.rigid) +
                                " (the inertia matrix M must be positive definite)";
    if (!(plant_inertia[i] > 0.0)) {
      fail_relation({added_path, rigid_path}, added_path,
                    number_text(plant_added[i]) + " makes the inertia " + std::string(t.formula) +
                        " = " + rounded(plant_inertia[i]) + " non-positive",
                    allowed);
    }
    if (nominal_inertia[i] > 0.0) continue;
    if (loop.nominal_vehicle) {
      // Located at the nominal model's own keys, else at the plant's (its defaults' source).
      const std::string nominal_added_path = "nominal_" + added_path;
      fail_relation(
          {nominal_added_path, "nominal_" + rigid_path, added_path, rigid_path}, nominal_added_path,
          number_text(nominal_added[i]) + " makes the nominal inertia " + std::string(t.formula) +
              " = " + rounded(nominal_inertia[i]) + " non-positive",
          allowed);
    }
    fail_relation({added_path, rigid_path, "nominal_scale"}, added_path,
                  number_text(plant_added[i]) + " makes the nominal inertia nominal_scale (" +
                      std::string(t.formula) + ") = " + rounded(nominal_inertia[i]) +
                      " non-positive",
                  allowed);
  }
}

// First-order lags integrated by RK4 with step h are accurate only for T >= h (and unstable
// for T < h / 2.79): the integrator must resolve them.
void Reader::check_time_constants(const Scenario& s) const {
  const double h = s.simulation.step;
  if (s.loop.thrusters.time_constant < h) {
    fail_relation({"thrusters.time_constant", "simulation.step"}, "thrusters.time_constant",
                  number_text(s.loop.thrusters.time_constant) +
                      " is shorter than simulation.step = " + number_text(h),
                  "time_constant >= step (the propeller lag must be resolved by the integrator)");
  }
  for (const NamedController& c : s.controllers) {
    const std::string path = "controllers." + c.name + ".observer.filter_time_constant";
    const double t = c.parameters.observer.filter_time_constant;
    if (t < h) {
      fail_relation({path, "simulation.step"}, path,
                    number_text(t) + " is shorter than simulation.step = " + number_text(h),
                    "filter_time_constant >= step (the equivalent-injection filter must be "
                    "resolved by the integrator)");
    }
  }
}

// The sensor's clock must fit the plant's step grid (sensor.hpp states the rules).
void Reader::check_sensor(const Scenario& s) const {
  const auto problem = sensor_problem(s.loop.sensor, s.simulation.step, "simulation.step");
  if (!problem) return;
  const std::string path = "sensor." + problem->field;
  fail_relation({path, "simulation.step"}, path, problem->problem, problem->allowed);
}

// A sampled controller's period 1 / rate_hz is a whole number of simulation steps, and its
// kernel's sub-step resolves the equivalent-injection filter (as the plant step must).
void Reader::check_sampling(const Scenario& s) const {
  const double h = s.simulation.step;
  for (const NamedController& c : s.controllers) {
    if (!c.sampling.sampled()) continue;
    const std::string path = "controllers." + c.name + ".rate_hz";
    const double rate = c.sampling.rate_hz;
    const double n = 1.0 / (rate * h);  // steps per period
    const double whole = std::round(n);
    if (!(whole >= 1.0) || std::abs(n - whole) > 1e-9 * n) {
      std::string nearest;
      if (n < 1.0) {
        nearest = rounded(1.0 / h);
      } else {
        const double slower = 1.0 / (std::ceil(n) * h);
        const double faster = 1.0 / (std::floor(n) * h);
        nearest = rounded(faster) + " or " + rounded(slower);
      }
      fail_relation({path, "simulation.step"}, path,
                    number_text(rate) + " Hz has a period of " + rounded(n) +
                        " steps of simulation.step = " + number_text(h),
                    "1 / rate_hz an integer multiple of simulation.step (rate_hz <= " +
                        rounded(1.0 / h) + "); nearest: " + nearest);
    }
    if (c.sampling.substeps == 0 && whole > 100000.0) {
      fail_relation({path, "simulation.step"}, path,
                    number_text(rate) + " Hz has a period of " + rounded(whole) +
                        " steps, and as many kernel sub-steps by default",
                    "at most 100000 sub-steps: a higher rate_hz, or substeps given explicitly");
    }
    const int substeps = c.sampling.resolved_substeps(h);
    const double substep = whole * h / substeps;
    const double t_f = c.parameters.observer.filter_time_constant;
    if (substep > t_f) {
      const std::string sub_path = "controllers." + c.name + ".substeps";
      fail_relation({sub_path, path, "controllers." + c.name + ".observer.filter_time_constant"},
                    sub_path,
                    std::to_string(substeps) + " sub-steps of the period " +
                        number_text(whole * h) + " s are " + rounded(substep) +
                        " s long, more than observer.filter_time_constant = " + number_text(t_f),
                    "substeps >= period / filter_time_constant = " + rounded(whole * h / t_f) +
                        " (the kernel's sub-step must resolve the filter)");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Overrides: `KEY.PATH=VALUE` replaces or creates one node of the tree.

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
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value_text);
  } catch (const YAML::DeepRecursion&) {
    throw bad("value nested too deeply; allowed: at most " + std::to_string(kMaxScenarioNesting) +
              " levels of lists and maps");
  } catch (const YAML::Exception& e) {
    throw bad("invalid YAML value '" + value_text + "': " + e.msg);
  }
  const OriginSource from{Origin::Kind::kOverride, "", text};
  DocumentBudget budget;
  Tree value = convert(parsed, from, origin, key, budget);

  // Walk to the target, creating missing maps on the way, then replace or add the target.
  Tree* node = &root;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (node->kind == Tree::Kind::kNull) node->kind = Tree::Kind::kMap;  // an empty section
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
        Tree defaults = load_tree(kPaperYaml, kDefaultSource, Origin::Kind::kDefault);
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

Scenario parse_tree(Tree root, std::string_view source, const std::vector<std::string>& overrides,
                    bool seed_controllers, const WorkLimits& limits) {
  for (const std::string& o : overrides) apply_override(root, o, seed_controllers);
  return Reader(source, limits).scenario(root);
}

// ---------------------------------------------------------------------------------------------
// Emitting.

bool all_equal(const Vec4& v) {
  // Bitwise, so that -0 and 0 stay distinct through a round trip.
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  return bits(v[0]) == bits(v[1]) && bits(v[0]) == bits(v[2]) && bits(v[0]) == bits(v[3]);
}

std::string yaml_vec4(const Vec4& v) {
  if (all_equal(v)) return number_text(v[0]);
  return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + ", " +
         number_text(v[3]) + "]";
}

std::string yaml_gain(const GainLaw& g) {
  if (!g.adaptive) return yaml_vec4(g.initial);
  return "{adaptive: true, rate: " + yaml_vec4(g.rate) + ", leakage: " + yaml_vec4(g.leakage) +
         ", initial: " + yaml_vec4(g.initial) + "}";
}

std::string yaml_key(std::string_view name) {
  // Names are [A-Za-z0-9_-]+; quote those YAML would not read back as the same plain string.
  if (name.front() == '-' || name == "null" || name == "Null" || name == "NULL") {
    return "\"" + std::string(name) + "\"";
  }
  return std::string(name);
}

class Emitter {
 public:
  void line(int indent, std::string_view key, std::string_view value = {}) {
    out_.append(static_cast<std::size_t>(indent) * 2, ' ');
    out_ += key;
    out_ += ':';
    if (!value.empty()) {
      out_ += ' ';
      out_ += value;
    }
    out_ += '\n';
  }
  void comment(std::string_view text) {
    out_ += "# ";
    out_ += text;
    out_ += '\n';
  }
  void derivatives(int indent, std::string_view key, Keys names, const Derivatives4& d) {
    line(indent, key);
    const double values[kDof] = {d.surge, d.sway, d.heave, d.yaw};
    int i = 0;
    for (std::string_view name : names) line(indent + 1, name, number_text(values[i++]));
  }
  void vehicle(std::string_view key, const VehicleParameters& v) {
    line(0, key);
    line(1, "mass", number_text(v.mass));
    line(1, "weight", number_text(v.weight));
    line(1, "buoyancy", number_text(v.buoyancy));
    line(1, "inertia_z", number_text(v.inertia_z));
    derivatives(1, "added_mass", kAddedMassKeys, v.added_mass);
    derivatives(1, "linear_damping", kLinearDampingKeys, v.linear_damping);
    derivatives(1, "quadratic_damping", kQuadraticDampingKeys, v.quadratic_damping);
  }
  void sine(std::string_view key, const SineParameters& s) {
    line(0, key);
    line(1, "amplitude", yaml_vec4(s.amplitude));
    line(1, "frequency_hz", yaml_vec4(s.frequency_hz));
    line(1, "phase", yaml_vec4(s.phase));
    line(1, "offset", yaml_vec4(s.offset));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

}  // namespace

const NamedController* Scenario::find(std::string_view name) const {
  for (const NamedController& c : controllers) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Scenario default_scenario() {
  Scenario s;  // the parameter structs' defaults are Table I and Section IV's
  s.loop.reference.amplitude = Vec4::Constant(0.1);  // eta_d = 0.1 sin(0.1 pi t)
  s.loop.reference.frequency_hz = Vec4::Constant(0.05);
  s.loop.disturbance.amplitude = Vec4::Constant(0.1);  // d = 0.1 sin(0.2 pi t)
  s.loop.disturbance.frequency_hz = Vec4::Constant(0.1);
  s.controllers = {
      {"antsmc", antsmc_preset(), {}}, {"ntsmc", ntsmc_preset(), {}}, {"smc", smc_preset(), {}}};
  return s;
}

std::string_view default_scenario_yaml() {
  return kPaperYaml;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return "";
  const std::vector<std::string_view> views(candidates.begin(), candidates.end());
  return suggestion(name, views);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const WorkLimits& limits) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw ScenarioError("cannot read scenario '" + path +
                        "': " + std::generic_category().message(errno));
  }
  std::string text;
  std::array<char, 8192> buffer;
  std::size_t n = 0;
  // Stops one block past the limit: a huge file (or /dev/zero) is refused, never read whole.
  while (text.size() <= kMaxScenarioBytes &&
         (n = std::fread(buffer.data(), 1, buffer.size(), file)) > 0) {
    text.append(buffer.data(), n);
  }
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  std::fclose(file);
  if (failed) {
    throw ScenarioError("cannot read scenario '" + path +
                        "': " + std::generic_category().message(error));
  }
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(message(
        path, "",
        "is more than " + std::to_string(kMaxScenarioBytes) + " bytes; a scenario is a few KiB",
        "at most " + std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)"));
  }
  // An empty file is almost always a mistake (a truncated copy, a wrong path), not a request
  // for the paper's values: refuse it rather than run the defaults.
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ScenarioError(path +
                        ": the scenario file is empty; give it at least one key, or omit "
                        "--scenario to run the paper's built-in scenario");
  }
  return parse_scenario(text, path, overrides, limits);
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides, const WorkLimits& limits) {
  return parse_tree(load_tree(yaml_text, source_name, Origin::Kind::kFile), source_name, overrides,
                    /*seed_controllers=*/true, limits);
}

Scenario default_scenario_with(const std::vector<std::string>& overrides,
                               const WorkLimits& limits) {
  return parse_tree(load_tree(kPaperYaml, kDefaultSource, Origin::Kind::kDefault), kDefaultSource,
                    overrides, /*seed_controllers=*/false, limits);
}

WorkLimits WorkLimits::none() {
  return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

double estimated_csv_bytes(const SimulationSettings& s) {
  const double rows = std::floor(std::round(s.duration / s.step) /
                                 std::max(1.0, std::round(s.log_interval / s.step))) +
                      1.0;
  return static_cast<double>(kCsvHeader.size() + 1) + rows * kCsvBytesPerRow;
}

std::string to_yaml(const Scenario& s) {
  Emitter e;
  e.comment("Resolved rovsmc scenario: every key explicit, numbers in shortest round-trip form.");
  const SimulationSettings& sim = s.simulation;
  e.line(0, "simulation");
  e.line(1, "duration", number_text(sim.duration));
  e.line(1, "step", number_text(sim.step));
  e.line(1, "log_interval", number_text(sim.log_interval));
  e.line(1, "settling_time", number_text(sim.settling_time));
  e.line(1, "convergence_band", number_text(sim.convergence_band));
  e.line(1, "observer_convergence_band", number_text(sim.observer_convergence_band));
  e.line(1, "divergence_limit", number_text(sim.divergence_limit));

  e.vehicle("vehicle", s.loop.plant);

  const ThrusterParameters& t = s.loop.thrusters;
  e.line(0, "thrusters");
  e.line(1, "angle_deg", number_text(t.angle_deg));
  e.line(1, "lever_arm", number_text(t.lever_arm));
  e.line(1, "max_forward", number_text(t.max_forward));
  e.line(1, "max_backward", number_text(t.max_backward));
  e.line(1, "time_constant", number_text(t.time_constant));
  e.line(1, "saturate", t.saturate ? "true" : "false");

  e.line(0, "nominal_scale", number_text(s.loop.nominal_scale));
  if (s.loop.nominal_vehicle) {
    e.comment("The observer/controller model (nominal_scale is not used):");
    e.vehicle("nominal_vehicle", *s.loop.nominal_vehicle);
  }
  e.sine("reference", s.loop.reference);
  e.sine("disturbance", s.loop.disturbance);

  e.line(0, "initial");
  e.line(1, "eta", yaml_vec4(s.initial.eta));
  e.line(1, "nu", yaml_vec4(s.initial.nu));
  e.line(1, "eta_hat", yaml_vec4(s.initial.eta_hat));
  e.line(1, "nu_hat", yaml_vec4(s.initial.nu_hat));

  const SensorParameters& sensor = s.loop.sensor;
  e.line(0, "sensor");
  e.line(1, "noise_std", yaml_vec4(sensor.noise_std));
  e.line(1, "bias", yaml_vec4(sensor.bias));
  e.line(1, "quantization", yaml_vec4(sensor.quantization));
  e.line(1, "rate_hz", number_text(sensor.rate_hz));
  e.line(1, "latency", number_text(sensor.latency));
  e.line(1, "seed", std::to_string(sensor.seed));

  e.line(0, "controllers");
  for (const NamedController& c : s.controllers) {
    const ObserverParameters& o = c.parameters.observer;
    const ControlLawParameters& l = c.parameters.law;
    e.line(1, yaml_key(c.name));
    e.line(2, "observer");
    e.line(3, "gamma1", yaml_vec4(o.gamma1));
    e.line(3, "gamma2", yaml_gain(o.gamma2));
    e.line(3, "filter_time_constant", number_text(o.filter_time_constant));
    e.line(2, "law");
    e.line(3, "alpha", yaml_vec4(l.alpha));
    e.line(3, "beta", yaml_vec4(l.beta));
    e.line(3, "k1", yaml_vec4(l.k1));
    e.line(3, "k2", yaml_vec4(l.k2));
    e.line(3, "phi", yaml_vec4(l.phi));
    e.line(3, "boundary_layer", yaml_vec4(l.boundary_layer));
    e.line(3, "gain", yaml_gain(l.gain));
    if (c.sampling.sampled()) {  // continuous controllers have no rate_hz key
      e.line(2, "rate_hz", number_text(c.sampling.rate_hz));
      e.line(2, "substeps", std::to_string(c.sampling.resolved_substeps(s.simulation.step)));
      e.line(2, "integrator", name(c.sampling.integrator));
    }
  }
  return e.take();
}

}  // namespace rovsmc
