// A YAML document as a scenario tree (scenario_tree.hpp): yaml-cpp's parser events built into a
// Tree with every value's origin, in one pass, within the input limits.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

namespace {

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
// are expanded: a few lines of `&a [*b, *b, ...]` make an exponential tree).
struct DocumentBudget {
  std::size_t nodes = 0;
};

// Builds the Tree of one document from yaml-cpp's parser events, in one pass and without
// yaml-cpp's node graph (YAML::Load builds one and the tree was converted from it: twice the
// allocation, and a second pass to count the documents). Every value is checked in document
// order as it arrives: its origin, the value budget (each use of an alias counting its whole
// subtree again), the nesting, the keys (plain names, no duplicates). The first such problem is
// kept, not thrown, so that a syntax error later in the stream still takes precedence, as it did
// when the whole stream was parsed first; `take()` throws it.
class TreeBuilder final : public YAML::EventHandler {
 public:
  TreeBuilder(const OriginSource& from, const Origin& top, std::string root_path)
      : from_(from), top_(top), root_path_(std::move(root_path)) {}

  /// The document's tree (null when it had no node), or the first problem found, thrown.
  Tree take() {
    if (error_) throw *error_;
    if (!done_) {
      Tree empty;
      empty.origin = top_;
      return empty;
    }
    return std::move(root_);
  }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    guarded([&] {
      Tree node;
      begin(mark, Tree::Kind::kNull, node);
      finish(std::move(node), anchor);
    });
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    guarded([&] { alias(mark, anchor); });
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    guarded([&] {
      if (at_key()) {
        key(mark, value, anchor);
        return;
      }
      Tree node;
      node.scalar = value;
      begin(mark, Tree::Kind::kScalar, node);
      finish(std::move(node), anchor);
    });
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    guarded([&] { open(mark, Tree::Kind::kList, anchor); });
  }
  void OnSequenceEnd() override {
    guarded([&] { close(); });
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    guarded([&] { open(mark, Tree::Kind::kMap, anchor); });
  }
  void OnMapEnd() override {
    guarded([&] { close(); });
  }

 private:
  // A list or map being built, with what its next child needs.
  struct Open {
    Tree tree;
    std::string path;
    YAML::anchor_t anchor = YAML::NullAnchor;
    int depth = 0;         // how many lists and maps enclose it
    bool has_key = false;  // a map: the next event is the value of `key`
    Key key;
  };

  // Where the next node goes: its path, the origin it falls back to and its depth.
  struct Place {
    std::string path;
    Origin fallback;
    int depth = 0;
  };

  template <class F>
  void guarded(F&& f) {
    if (error_ || done_) return;
    try {
      f();
    } catch (const ScenarioError& e) {
      error_ = e;
    }
  }

  bool at_key() const {
    return !open_.empty() && open_.back().tree.kind == Tree::Kind::kMap && !open_.back().has_key;
  }

  Place place() const {
    if (open_.empty()) return {root_path_, top_, 0};
    const Open& parent = open_.back();
    if (parent.tree.kind == Tree::Kind::kList) {
      return {parent.path + "[" + std::to_string(parent.tree.children.size()) + "]",
              parent.tree.origin, parent.depth + 1};
    }
    return {join(parent.path, parent.key.name), parent.key.origin, parent.depth + 1};
  }

  // One value counted against the budget and, a list or map, the nesting.
  void account(const Tree& node, const std::string& path, int depth) {
    if (++budget_.nodes > kMaxScenarioValues) {
      fail(node.origin, from_.source, path,
           "more than " + std::to_string(kMaxScenarioValues) +
               " values (counting each use of a YAML alias)",
           "at most " + std::to_string(kMaxScenarioValues) + " values in a scenario");
    }
    if ((node.kind == Tree::Kind::kList || node.kind == Tree::Kind::kMap) &&
        depth >= kMaxScenarioNesting) {
      nested_too_deep(node.origin, path);
    }
  }

  [[noreturn]] void nested_too_deep(const Origin& at, const std::string& path) const {
    fail(at, from_.source, path,
         "nested more than " + std::to_string(kMaxScenarioNesting) + " levels deep",
         "at most " + std::to_string(kMaxScenarioNesting) + " levels of lists and maps");
  }

  // The origin and checks of a new node at the next place, which it returns (a map's key that
  // is not a scalar is refused).
  Place begin(const YAML::Mark& mark, Tree::Kind kind, Tree& node) {
    node.kind = kind;
    if (at_key()) bad_key(from_.at(mark, open_.back().tree.origin), kind);
    Place p = place();
    node.origin = from_.at(mark, p.fallback);
    account(node, p.path, p.depth);
    return p;
  }

  // A key that is not a plain name: what it is, without its contents (not read yet).
  [[noreturn]] void bad_key(const Origin& at, Tree::Kind kind) const {
    const char* found = kind == Tree::Kind::kNull   ? "nothing (null)"
                        : kind == Tree::Kind::kList ? "a list"
                                                    : "a map";
    fail(at, from_.source, open_.back().path,
         std::string("expected a key (a plain name), found ") + found);
  }

  // A map's key; an anchored one is kept for aliases as the scalar it is.
  void key(const YAML::Mark& mark, const std::string& name, YAML::anchor_t anchor) {
    const Origin at = from_.at(mark, open_.back().tree.origin);
    if (anchor != YAML::NullAnchor) {
      Tree& kept = anchors_[anchor];
      kept.kind = Tree::Kind::kScalar;
      kept.origin = at;
      kept.scalar = name;
    }
    name_key(at, name);
  }

  void name_key(const Origin& at, const std::string& name) {
    Open& map = open_.back();
    map.key = Key{name, at};
    if (map.tree.find(name) != nullptr) {
      std::string first;
      for (const Key& k : map.tree.keys) {
        if (k.name == name && k.origin.kind == Origin::Kind::kFile) {
          first = " (first given at line " + std::to_string(k.origin.line) + ")";
        }
      }
      fail(at, from_.source, join(map.path, name), "duplicate key" + first);
    }
    map.has_key = true;
  }

  void open(const YAML::Mark& mark, Tree::Kind kind, YAML::anchor_t anchor) {
    Open next;
    Place p = begin(mark, kind, next.tree);
    next.path = std::move(p.path);
    next.depth = p.depth;
    next.anchor = anchor;
    open_.push_back(std::move(next));
  }

  void close() {
    Open done = std::move(open_.back());
    open_.pop_back();
    finish(std::move(done.tree), done.anchor);
  }

  // A complete node into its parent (or as the root); an anchored one kept for its aliases.
  void finish(Tree node, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = node;
    if (open_.empty()) {
      root_ = std::move(node);
      done_ = true;
      return;
    }
    Open& parent = open_.back();
    if (parent.tree.kind == Tree::Kind::kMap) {
      // An empty value (`key:`) is marked at the next token; point at its key instead.
      if (node.kind == Tree::Kind::kNull) node.origin = parent.key.origin;
      parent.tree.keys.push_back(std::move(parent.key));
      parent.has_key = false;
    }
    parent.tree.children.push_back(std::move(node));
  }

  // A use of an anchored node: a copy, counted as if written out here.
  void alias(const YAML::Mark& mark, YAML::anchor_t anchor) {
    const auto found = anchors_.find(anchor);
    if (found == anchors_.end()) {
      // The parser knows the anchor, so it is still open: an alias inside its own node, a tree
      // without end.
      nested_too_deep(from_.at(mark, at_key() ? open_.back().tree.origin : place().fallback),
                      at_key() ? open_.back().path : place().path);
    }
    const Tree& target = found->second;
    if (at_key()) {
      if (target.kind != Tree::Kind::kScalar) bad_key(target.origin, target.kind);
      name_key(target.origin, target.scalar);
      return;
    }
    const Place p = place();
    account_all(target, p.path, p.depth);
    finish(target, YAML::NullAnchor);
  }

  void account_all(const Tree& node, const std::string& path, int depth) {
    account(node, path, depth);
    for (std::size_t i = 0; i < node.children.size(); ++i) {
      account_all(node.children[i],
                  node.kind == Tree::Kind::kList ? path + "[" + std::to_string(i) + "]"
                                                 : join(path, node.keys[i].name),
                  depth + 1);
    }
  }

  const OriginSource& from_;
  Origin top_;
  std::string root_path_;
  DocumentBudget budget_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, Tree> anchors_;
  Tree root_;
  bool done_ = false;
  std::optional<ScenarioError> error_;
};

}  // namespace

namespace {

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

}  // namespace

Tree load_tree(std::string_view text, std::string_view source, Origin::Kind kind,
               const DocumentNames& names) {
  if (text.size() > kMaxScenarioBytes) fail_too_large(source, text.size());
  const OriginSource from{kind, source, {}};
  Origin top;
  top.kind = kind;
  if (kind == Origin::Kind::kFile) top.line = top.column = 1;
  // The first document is built; the rest are only counted. yaml-cpp 0.7 never finishes some
  // invalid streams: after a stray ',' HandleNextDocument() returns one more empty document
  // forever, allocating as it goes (jbeder/yaml-cpp#1040, fixed upstream after 0.8.0 by #1319;
  // found here by fuzz_scenario_yaml, tests/fuzz_regressions/), so at most kMaxDocuments are.
  constexpr int kMaxDocuments = 16;
  TreeBuilder builder(from, top, "");
  DocumentCounter counter;
  int count = 0;
  try {
    std::istringstream in{std::string(text)};
    YAML::Parser parser(in);
    if (parser.HandleNextDocument(builder)) {
      ++count;
      while (count <= kMaxDocuments && parser.HandleNextDocument(counter)) ++count;
    }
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
      const std::string problem = names.syntax.empty()
                                      ? "invalid YAML at line " + line + ", column " + column
                                      : std::string(names.syntax);
      throw ScenarioError(message(where, "", problem + ": " + e.msg));
    }
    throw ScenarioError(message(where, "", "invalid YAML: " + e.msg));
  }
  if (count > kMaxDocuments) {
    throw ScenarioError(message(source, "",
                                "invalid YAML: the parser finds no end to it (more than " +
                                    std::to_string(kMaxDocuments) +
                                    " documents; a stray ',' outside [ ] or { } does this)"));
  }
  if (count == 0) return Tree{Tree::Kind::kNull, top, {}, {}, {}};
  if (count > 1) {
    fail(from.at(counter.starts[0], top), source, "",
         std::string(names.one) + " is one YAML document, found " + std::to_string(count));
  }
  Tree root = builder.take();
  if (root.kind != Tree::Kind::kMap && root.kind != Tree::Kind::kNull) {
    fail(root.origin, source, "",
         "expected a map of " + std::string(names.top_map) + ", found " + describe(root));
  }
  return root;
}

Tree load_value(const std::string& override_text, const std::string& value_text,
                const std::string& key, const Origin& origin) {
  const auto bad = [&](std::string_view problem) -> ScenarioError {
    return ScenarioError("--set " + override_text + ": " + std::string(problem));
  };
  const OriginSource from{Origin::Kind::kOverride, "", override_text};
  TreeBuilder builder(from, origin, key);
  try {
    std::istringstream in(value_text);
    YAML::Parser parser(in);
    parser.HandleNextDocument(builder);  // the first document, as YAML::Load reads
  } catch (const YAML::DeepRecursion&) {
    throw bad("value nested too deeply; allowed: at most " + std::to_string(kMaxScenarioNesting) +
              " levels of lists and maps");
  } catch (const YAML::Exception& e) {
    throw bad("invalid YAML value '" + value_text + "': " + e.msg);
  }
  return builder.take();
}

}  // namespace rovsmc::detail
