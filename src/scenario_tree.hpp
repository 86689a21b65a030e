// The scenario's YAML tree, internal (not installed): a document as a tree whose every node
// remembers where it came from (a line and column of a file, an override `--set ...`, or the
// built-in default), read within the input limits of scenario.hpp, edited by overrides, and
// turned into values by NodeReader with messages that name the location, the key and the
// allowed range. Shared by the scenario reader and the study file reader.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/types.hpp"

namespace rovsmc::detail {

// Error locations fall back to this name for values of the built-in default.
inline constexpr std::string_view kDefaultSource = "<default scenario>";

struct Origin {
  enum class Kind { kFile, kOverride, kDefault };
  Kind kind = Kind::kDefault;
  int line = 0;               // 1-based, kFile only
  int column = 0;             // 1-based, kFile only
  std::string override_text;  // the whole `KEY=VALUE`, kOverride only
  std::string file;           // kFile: the file, when not the document's own (a vehicle file)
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
  /// The key `key` of this map (its name and where it was given), or nullptr.
  const Key* key(std::string_view key) const;
};

/// "parent.key", or "key" at the top.
std::string join(std::string_view parent, std::string_view key);
/// What a node is, for a message: "'abc'", "a map", "a list of 3 values", "nothing (null)".
std::string describe(const Tree& node);
/// `LOCATION: PATH: PROBLEM; allowed: ALLOWED`, leaving out the empty parts.
std::string message(std::string_view location, std::string_view path, std::string_view problem,
                    std::string_view allowed = {});
/// "file:line:column", "--set KEY=VALUE" or the source name.
std::string location(const Origin& origin, std::string_view source);
/// Throws ScenarioError(message(location(at, source), path, problem, allowed)).
[[noreturn]] void fail(const Origin& at, std::string_view source, std::string_view path,
                       std::string_view problem, std::string_view allowed = {});
[[noreturn]] void fail_too_large(std::string_view what, std::size_t bytes);

/// How messages name a document: a scenario (the default) or a study file.
struct DocumentNames {
  std::string_view one = "a scenario";  ///< "... is one YAML document"
  std::string_view top_map = "sections (simulation, vehicle, thrusters, ...)";
  /// A syntax error: "invalid YAML at line L, column C: ..." when empty, else "SYNTAX: ...".
  std::string_view syntax = {};
};

/// One YAML document within the input limits (kMaxScenarioBytes, kMaxScenarioNesting,
/// kMaxScenarioValues); null for an empty document.
Tree load_tree(std::string_view text, std::string_view source, Origin::Kind kind,
               const DocumentNames& names = {});

/// The value of the override `override_text` (`KEY=VALUE`): `value_text`, the first YAML
/// document of it, at `key`, every node given `origin`, within the input limits.
Tree load_value(const std::string& override_text, const std::string& value_text,
                const std::string& key, const Origin& origin);

/// Applies `KEY.PATH=VALUE` to `root`, creating missing maps on the way. A key under
/// `controllers` of a tree without one seeds the default controllers first when
/// `seed_controllers` (a file without `controllers` runs the default set). In a list of maps
/// with `name` keys (thrusters.layout) a part of the path names an item: layout.NAME.KEY.
void apply_override(Tree& root, const std::string& text, bool seed_controllers);

// ---------------------------------------------------------------------------------------------
// Numbers: YAML decimals or a fraction a/b, always finite.

enum class NumberStatus { kOk, kNotANumber, kNonFinite, kOutOfRange, kZeroDivisor };

std::string_view trim(std::string_view s);
NumberStatus parse_number(std::string_view text, double& out);
/// Shortest text that parses back to exactly `value`, with ".0" before a bare exponent
/// ("1.0e-300") so that YAML 1.1 readers (PyYAML) also see a float.
std::string number_text(double value);
/// A computed value for a message, without rounding noise.
std::string rounded(double value);
/// A size for a message: "2.4 GB" (decimal units, as disks are sold).
std::string bytes_text(double bytes);

// ---------------------------------------------------------------------------------------------
// Names: did-you-mean.

using Keys = std::span<const std::string_view>;

/// "; did you mean 'mass'?" when a key is close, else "; allowed: a, b, c".
std::string suggestion(std::string_view key, Keys allowed);
/// The allowed name closest to a mistyped one, if any is close, else empty.
std::string_view closest(std::string_view key, Keys allowed);
/// "a, b, c".
std::string listed(Keys allowed);

// ---------------------------------------------------------------------------------------------
// Allowed ranges. `allowed` is the message text, `{}` standing for the key's name.

struct Rule {
  bool (*accepts)(double);
  std::string_view allowed;
};

/// The rule's message for the key at `path` ("controllers.x.law.alpha[2]" -> "alpha").
std::string allowed_text(const Rule& rule, std::string_view path);

/// Values out of a tree, with messages located at the node that holds them.
class NodeReader {
 public:
  explicit NodeReader(std::string_view source) : source_(source) {}

  std::string_view source() const { return source_; }

  [[noreturn]] void fail(const Origin& at, std::string_view path, std::string_view problem,
                         std::string_view allowed = {}) const {
    detail::fail(at, source_, path, problem, allowed);
  }

  /// A finite number (or fraction) that `rule` accepts.
  double number(const Tree& node, const std::string& path, const Rule& rule) const;
  /// A finite number that `accepts` (a callable on the value), else "V is out of range" with
  /// `allowed`: the study and tuning files' own rules.
  template <class Accepts>
  double number(const Tree& node, const std::string& path, Accepts accepts,
                const std::string& allowed) const {
    const double v = number(node, path, Rule{[](double) { return true; }, ""});
    if (!accepts(v)) fail(node.origin, path, out_of_range(v), allowed);
    return v;
  }
  /// A number for all four DOF, or a list of four.
  Vec4 vec4(const Tree& node, const std::string& path, const Rule& rule) const;
  /// A list of three numbers [x, y, z].
  Vec3 vec3(const Tree& node, const std::string& path, const Rule& rule) const;
  /// A scalar's text.
  const std::string& text(const Tree& node, const std::string& path,
                          std::string_view allowed) const;
  bool boolean(const Tree& node, const std::string& path) const;
  /// A whole number in [0, 2^64 - 1], in decimal digits; `allowed` names the range.
  std::uint64_t unsigned_integer(const Tree& node, const std::string& path,
                                 std::string_view allowed) const;
  /// A scalar that must be one of `allowed`, the names of a `what` ("preset"; `a_what`:
  /// "a preset"); fails with the closest allowed name otherwise.
  const std::string& name_in(const Tree& node, const std::string& path, std::string_view what,
                             std::string_view a_what, Keys allowed) const;
  /// A section: a map, or null for an empty one.
  void expect_section(const Tree& node, std::string_view path) const;
  /// A section whose keys are all in `allowed` (an unknown one fails with a did-you-mean).
  void check_keys(const Tree& node, std::string_view path, Keys allowed) const;

 private:
  static std::string out_of_range(double value);  // "V is out of range"
  std::string_view source_;
};

}  // namespace rovsmc::detail
