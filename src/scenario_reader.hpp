// The scenario reader's two classes, internal (not installed): Reader, which reads a tree
// (scenario_tree.hpp) on top of the default scenario, and FieldReader, the archive that reads
// one map of the tree into the fields of a struct (scenario_fields.hpp). Reader's parts: the
// top-level assembly and the entry points (scenario_reader.cpp), the vehicle blocks
// (scenario_read_vehicle.cpp), the controllers (scenario_read_controllers.cpp) and the
// relations between values (scenario_relations.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_files.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

// Called with the key path (relative to a controller) of a value the file does not give.
using MissingKey = std::function<void(const std::string&)>;

// Reads a tree on top of the default scenario, checking every value as it goes and the
// relations between values at the end.
class Reader : public NodeReader {
 public:
  Reader(std::string_view source, const WorkLimits& limits) : NodeReader(source), limits_(limits) {}

  Scenario scenario(const Tree& root);
  // The relations between values, checked after every value is read or set.
  void check_relations(const Scenario& s) const;

  // Where each scalar that takes part in a relation came from, by key path.
  std::map<std::string, Origin, std::less<>> origins;

  void read_nominal_vehicle(const Tree& root, ClosedLoopParameters& loop);
  void read_layout(const Tree& section, const std::string& path, ThrusterParameters& t,
                   const std::vector<const Key*>& shortcut_given);
  std::vector<NamedController> read_controllers(const Tree& node);
  GainLaw read_gain(const Tree* node, const std::string& path,
                    const std::function<const GainLaw&(std::string_view)>& base) const;

 private:
  // For a relation between values: locates the error at the first of `paths` the user gave
  // (a file line or an override); else at the source as a whole.
  [[noreturn]] void fail_relation(std::initializer_list<std::string_view> paths,
                                  std::string_view path, std::string_view problem,
                                  std::string_view allowed) const {
    for (std::string_view p : paths) {
      const auto it = origins.find(p);
      if (it != origins.end() && it->second.kind != Origin::Kind::kDefault) {
        fail(it->second, path, problem, allowed);
      }
    }
    fail(Origin{}, path, problem, allowed);
  }

  NamedController read_controller(const Key& key, const Tree& node);
  void read_open_loop(const Tree& node, const std::string& path, OpenLoopParameters& o);
  void read_excitations(const Tree& node, const std::string& path, bool tau_given,
                        OpenLoopParameters& o);
  void read_plugin(const Tree& node, const std::string& path, ControllerParameters& c);
  void check_open_loop(const Scenario& s) const;
  void check_allocation(const Scenario& s) const;

  void check_simulation(const SimulationSettings& s) const;
  void check_multiple(std::string_view path, double value, double step) const;
  void check_vehicle(const ClosedLoopParameters& loop) const;
  void check_time_constants(const Scenario& s) const;
  void check_sensor(const Scenario& s) const;
  void check_sampling(const Scenario& s) const;
  void check_compositions(const Scenario& s) const;

  WorkLimits limits_;
};

// The archive that reads one map of the tree into the fields of a struct (scenario_fields.hpp):
// a field the map does not give keeps its value, or, for a controller without a preset, is
// reported to `missing`.
class FieldReader {
 public:
  FieldReader(Reader& reader, const Tree& node, std::string path, std::string relative,
              const MissingKey* missing, bool thruster = false)
      : r_(reader),
        node_(node),
        path_(std::move(path)),
        relative_(std::move(relative)),
        missing_(missing),
        thruster_(thruster) {}

  void number(const Field& f, double& out) {
    if (const Tree* n = given(f.key)) {
      const std::string p = join(path_, f.key);
      out = r_.number(*n, p, f.rule);
      r_.origins[p] = n->origin;
    }
  }
  void per_dof(const Field& f, Vec4& out) {
    if (const Tree* n = given(f.key)) out = r_.vec4(*n, join(path_, f.key), f.rule);
  }
  void flag(const Field& f, bool& out) {
    if (const Tree* n = given(f.key)) out = r_.boolean(*n, join(path_, f.key));
  }
  void integer(const Field& f, std::uint64_t& out) {
    if (const Tree* n = given(f.key)) {
      out = r_.unsigned_integer(*n, join(path_, f.key), f.rule.allowed);
    }
  }
  void count(const Field& f, int& out) {
    if (const Tree* n = given(f.key)) {
      const std::string p = join(path_, f.key);
      out = static_cast<int>(r_.number(*n, p, f.rule));
      r_.origins[p] = n->origin;
    }
  }
  void choice(const Field& f, Integrator& out) {
    choice_in<kIntegrators>(f, out, f.key, "an integrator");
  }
  void choice(const Field& f, AllocationMethod& out) {
    choice_in<kAllocationMethods>(f, out, "allocation method", "an allocation method");
  }
  // A composition's type (composition.hpp): optional even without a preset (the paper's).
  template <class T>
  void choice(const Field& f, T& out) {
    if (const Tree* n = node_.find(f.key)) {
      static constexpr auto names = names_of(names_table(T{}));
      out = *value_named(names_table(T{}),
                         r_.name_in(*n, join(path_, f.key), f.key, "a type", names));
    }
  }
  // The keys of a variant not chosen are refused, naming the type that has them.
  template <class Visit>
  void variant(const Field& type, std::string_view which, std::string_view chosen, Visit&& visit) {
    if (which == chosen) {
      visit(*this);
      return;
    }
    for (std::string_view key : keys_of(visit)) {
      if (const Tree* n = node_.find(key)) {
        const std::string t(type.key);
        r_.fail(n->origin, join(path_, key),
                "'" + std::string(key) + "' is a key of " + t + " " + std::string(which) +
                    ", and this one's " + t + " is " + std::string(chosen),
                t + ": " + std::string(which) + " with it, or not this key");
      }
    }
  }
  // A name of `Table` (names.hpp), with the reader's message for any other.
  template <const auto& Table, class T>
  void choice_in(const Field& f, T& out, std::string_view what, std::string_view a_what) {
    if (const Tree* n = given(f.key)) {
      static constexpr auto names = names_of(Table);
      out = *value_named(Table, r_.name_in(*n, join(path_, f.key), what, a_what, names));
    }
  }
  // One number for every thruster (count 0), or a list of 1..kMaxThrusters (its length is
  // checked against the layout in check_allocation()).
  void per_thruster(const Field& f, ThrustVector& out, int& count) {
    const Tree* n = given(f.key);
    if (n == nullptr) return;
    const std::string p = join(path_, f.key);
    r_.origins[p] = n->origin;
    if (n->kind == Tree::Kind::kScalar) {
      out = ThrustVector::Constant(r_.number(*n, p, f.rule));
      count = 0;
      return;
    }
    if (n->kind != Tree::Kind::kList || n->children.empty() ||
        n->children.size() > static_cast<std::size_t>(kMaxThrusters)) {
      r_.fail(n->origin, p,
              "expected a number or a list of one number per thruster, found " + describe(*n),
              "one number for all, or one per thruster, each " + allowed_text(f.rule, f.key));
    }
    out = ThrustVector::Ones();
    count = static_cast<int>(n->children.size());
    for (int i = 0; i < count; ++i) {
      out[i] = r_.number(n->children[static_cast<std::size_t>(i)],
                         p + "[" + std::to_string(i) + "]", f.rule);
    }
  }
  void text(const Field& f, std::string& out) {
    if (const Tree* n = required(f.key)) out = r_.text(*n, join(path_, f.key), f.rule.allowed);
  }
  void vector3(const Field& f, Vec3& out) {
    if (const Tree* n = required(f.key)) out = r_.vec3(*n, join(path_, f.key), f.rule);
  }
  // Read as any number; a layout refuses the keys given with it (layout(), which comes later).
  void shortcut(const Field& f, double& out, const std::vector<ThrusterSpec>&) {
    number(f, out);
    const Key* k = node_.key(f.key);
    if (k != nullptr && k->origin.kind != Origin::Kind::kDefault) shortcut_given_.push_back(k);
  }
  void layout(const Field&, ThrusterParameters& t) {
    r_.read_layout(node_, path_, t, shortcut_given_);
  }
  void gain(const Field& f, GainLaw& out) {
    const std::string key(f.key);
    out = r_.read_gain(node_.find(key), join(path_, key),
                       [&](std::string_view suffix) -> const GainLaw& {
                         if (missing_) (*missing_)(join(relative_, key) + std::string(suffix));
                         return out;
                       });
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    static const Tree kEmpty;
    const Tree* n = node_.find(key);
    const std::string p = join(path_, key);
    if (n) r_.check_keys(*n, p, keys_of(visit));
    FieldReader sub(r_, n ? *n : kEmpty, p, join(relative_, key), missing_);
    visit(sub);
  }
  void nominal_vehicle(std::string_view key, ClosedLoopParameters& loop) {
    if (node_.find(key) != nullptr) r_.read_nominal_vehicle(node_, loop);
  }
  void controllers(std::string_view key, std::vector<NamedController>& out) {
    if (const Tree* n = node_.find(key)) out = r_.read_controllers(*n);
  }

 private:
  // The node of `key`, or null (after telling `missing_`, if set).
  const Tree* given(std::string_view key) const {
    const Tree* n = node_.find(key);
    if (n == nullptr && missing_ != nullptr) (*missing_)(join(relative_, key));
    return n;
  }
  // A thruster's name, position and direction have no default.
  const Tree* required(std::string_view key) const {
    const Tree* n = given(key);
    if (n == nullptr && thruster_) {
      r_.fail(node_.origin, join(path_, key),
              "not given (every thruster of a layout gives its name, position and direction)");
    }
    return n;
  }

  Reader& r_;
  const Tree& node_;
  std::string path_;
  std::string relative_;
  const MissingKey* missing_;
  bool thruster_;                           // a layout's thruster
  std::vector<const Key*> shortcut_given_;  // eq. (7)'s keys, given by the user
};

}  // namespace rovsmc::detail
