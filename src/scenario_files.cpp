// Where a scenario's tree comes from: a scenario file, the built-in default, --set overrides,
// and the vehicle files that `vehicle: NAME_OR_PATH` and `nominal_vehicle: NAME_OR_PATH`
// splice in (a built-in vehicle, compiled in from vehicles/NAME.yaml, or a file).
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_files.hpp"
#include "scenario_tree.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;
using namespace detail;

// Marks every node and key of `tree` as coming from `file` (a document read into another).
void stamp_file(Tree& tree, const std::string& file) {
  if (tree.origin.kind == Origin::Kind::kFile) tree.origin.file = file;
  for (Key& k : tree.keys) {
    if (k.origin.kind == Origin::Kind::kFile) k.origin.file = file;
  }
  for (Tree& child : tree.children) stamp_file(child, file);
}

// The text of the file at `path` (a `what`: "scenario", "vehicle file"), read at most
// kMaxScenarioBytes + one block, so that /dev/zero is refused unread.
std::string read_limited(const std::string& path, std::string_view what) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw ScenarioError("cannot read " + std::string(what) + " '" + path +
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
    throw ScenarioError("cannot read " + std::string(what) + " '" + path +
                        "': " + std::generic_category().message(error));
  }
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(message(path, "",
                                "is more than " + std::to_string(kMaxScenarioBytes) + " bytes; a " +
                                    std::string(what) + " is a few KiB",
                                "at most " + std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)"));
  }
  return text;
}

// A vehicle file's sections: the scenario's sections of the same names.
constexpr std::array<std::string_view, 2> kVehicleSections = {"vehicle", "thrusters"};

// A vehicle is named by a path when the text has a '/' or ends in .yaml, else by a built-in name.
bool is_path(std::string_view spec) {
  return spec.find('/') != std::string_view::npos || spec.ends_with(".yaml");
}

// The archive that checks a vehicle file's keys: an unknown one fails at once with its
// did-you-mean (a mistyped key would otherwise only show as the key it should have been,
// missing), and the keys the file does not give are listed: every key of `vehicle` and
// `thrusters` (a missing one would silently take the paper's POLARIS value) except saturate,
// a choice of the run, and thrusters.allocation; with a layout, not angle_deg and lever_arm, and
// the thrusters' limits and lag in the section or in every thruster.
class VehicleFileKeys {
 public:
  VehicleFileKeys(const NodeReader& reader, const Tree& node, std::string path,
                  std::vector<std::string>& missing)
      : reader_(reader), node_(node), path_(std::move(path)), out_(missing) {}

  void number(const Field& f, const auto&) { need(f.key); }
  void per_dof(const Field& f, const auto&) { need(f.key); }
  void flag(const Field&, const auto&) {}
  void choice(const Field&, const auto&) {}
  void count(const Field&, const auto&) {}
  void per_thruster(const Field&, const auto&, const auto&) {}
  void shortcut(const Field& f, const auto&, const auto&) {
    if (node_.find(kLayout.key) == nullptr) need(f.key);
  }
  void layout(const Field& f, const auto&) {
    const Tree* n = node_.find(f.key);
    if (n == nullptr || n->kind != Tree::Kind::kList) return;  // the reader says what is wrong
    const std::vector<std::string_view> keys = keys_of([](auto& a) {
      ThrusterSpec spec;
      fields(a, spec);
    });
    const std::string p = join(path_, f.key);
    for (std::size_t i = 0; i < n->children.size(); ++i) {
      const Tree& entry = n->children[i];
      if (entry.kind == Tree::Kind::kMap) {
        reader_.check_keys(entry, p + "[" + std::to_string(i) + "]", keys);
      }
    }
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    const Tree* n = node_.find(key);
    if (key == kAllocationSection) return;  // optional: the allocator is a choice of the run
    if (n == nullptr) {
      out_.push_back(join(path_, key));
    } else if (n->kind == Tree::Kind::kMap) {  // anything else: the reader says what is wrong
      reader_.check_keys(*n, join(path_, key), keys_of(visit));
      VehicleFileKeys sub(reader_, *n, join(path_, key), out_);
      visit(sub);
    }
  }

 private:
  void need(std::string_view key) {
    if (node_.find(key) != nullptr) return;
    const Tree* layout = node_.find(kLayout.key);
    if (layout != nullptr && layout->kind == Tree::Kind::kList &&
        std::all_of(layout->children.begin(), layout->children.end(), [&](const Tree& t) {
          return t.kind == Tree::Kind::kMap && t.find(key) != nullptr;
        })) {
      return;
    }
    out_.push_back(join(path_, key));
  }

  const NodeReader& reader_;
  const Tree& node_;
  std::string path_;
  std::vector<std::string>& out_;
};

// The text and the name (for messages) of the vehicle `spec` that a scenario names at `at`.
std::pair<std::string, std::string> vehicle_text(const Tree& at, std::string_view source,
                                                 std::string_view key,
                                                 const std::string& directory) {
  const std::string& spec = at.scalar;
  if (is_path(spec)) {
    fs::path path(spec);
    if (path.is_relative() && !directory.empty()) path = fs::path(directory) / path;
    const std::string file = path.lexically_normal().string();
    // A device or a pipe (/dev/stdin) could block the read: a vehicle file is a file.
    std::error_code error;
    if (fs::exists(file, error) && !fs::is_regular_file(file, error)) {
      fail(at.origin, source, key, "'" + file + "' is not a regular file",
           "the path of a vehicle file");
    }
    try {
      return {read_limited(file, "vehicle file"), file};
    } catch (const ScenarioError& e) {
      fail(at.origin, source, key, e.what());
    }
  }
  const std::string_view text = builtin_vehicle_yaml(spec);
  if (text.empty()) {
    std::string names;
    for (const std::string& n : builtin_vehicle_names()) names += (names.empty() ? "" : ", ") + n;
    const std::vector<std::string> known = builtin_vehicle_names();
    const std::vector<std::string_view> views(known.begin(), known.end());
    const std::string_view best = closest(spec, views);
    fail(at.origin, source, key,
         "unknown vehicle '" + spec + "'" +
             (best.empty() ? "" : " (did you mean '" + std::string(best) + "'?)"),
         "a built-in vehicle (" + names +
             "), the path of a vehicle file (with a '/' or ending in .yaml), or a map of the "
             "vehicle's keys");
  }
  return {std::string(text), "vehicles/" + spec + ".yaml"};
}

// The vehicle file named at `at` (the scalar of `vehicle` or `nominal_vehicle`): a map of
// exactly the sections vehicle and thrusters, every key given, its nodes marked with the
// file's name so that every later message about a value names the vehicle file and line.
Tree vehicle_file(const Tree& at, std::string_view source, std::string_view key,
                  const std::string& directory) {
  const auto [text, file] = vehicle_text(at, source, key, directory);
  Tree root = load_tree(text, file, Origin::Kind::kFile,
                        {"a vehicle file", "sections (vehicle and thrusters)", {}});
  stamp_file(root, file);
  const NodeReader reader(file);
  reader.check_keys(root, "", kVehicleSections);
  for (std::string_view section : kVehicleSections) {
    if (root.find(section) == nullptr) {
      reader.fail(root.origin, section, "not given",
                  "a vehicle file has the two sections vehicle and thrusters");
    }
  }
  std::vector<std::string> missing;
  VehicleFileKeys keys(reader, root, "", missing);
  keys.section(kVehicleSections[0], [](auto& a) {
    VehicleParameters v;
    fields(a, v);
  });
  keys.section(kVehicleSections[1], [](auto& a) {
    ThrusterParameters t;
    fields(a, t);
  });
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    const std::string section = missing.front().substr(0, missing.front().find('.'));
    reader.fail(root.key(section)->origin, section,
                "a vehicle file gives every key; missing: " + list,
                "every key of vehicle and thrusters but saturate (a missing one would take the "
                "paper's POLARIS value); with a layout, no angle_deg and lever_arm, and "
                "max_forward, max_backward and time_constant in thrusters or in every thruster");
  }
  return root;
}

void set_section(Tree& root, std::string_view key, Tree value, const Origin& key_origin) {
  if (Tree* t = root.find(key)) {
    *t = std::move(value);
    return;
  }
  root.keys.push_back({std::string(key), key_origin});
  root.children.push_back(std::move(value));
}

// `top` on top of `base`: maps key by key, anything else replaced.
void merge(Tree& base, const Tree& top) {
  if (base.kind != Tree::Kind::kMap || top.kind != Tree::Kind::kMap) {
    base = top;
    return;
  }
  for (std::size_t i = 0; i < top.keys.size(); ++i) {
    if (Tree* b = base.find(top.keys[i].name)) {
      merge(*b, top.children[i]);
    } else {
      base.keys.push_back(top.keys[i]);
      base.children.push_back(top.children[i]);
    }
  }
}

// Splices in the vehicle files `root` names. A named vehicle replaces the sections vehicle and
// thrusters, and `changes` (the thrusters keys of the scenario file that named a vehicle, taken
// from `root` when `from_file`) apply on top; a named nominal vehicle is the file's vehicle.
void splice_vehicles(Tree& root, std::string_view source, const std::string& directory,
                     Tree& changes, bool from_file) {
  if (root.kind != Tree::Kind::kMap) return;
  const std::string_view vehicle = kVehicleSections[0];
  const std::string_view thrusters = kVehicleSections[1];
  if (Tree* v = root.find(vehicle); v != nullptr && v->kind == Tree::Kind::kScalar) {
    Tree file = vehicle_file(*v, source, vehicle, directory);
    if (const Tree* t = root.find(thrusters); from_file && t != nullptr) changes = *t;
    *v = std::move(*file.find(vehicle));
    set_section(root, thrusters, std::move(*file.find(thrusters)), root.key(vehicle)->origin);
    if (changes.kind != Tree::Kind::kNull) merge(*root.find(thrusters), changes);
  }
  if (Tree* n = root.find("nominal_vehicle"); n != nullptr && n->kind == Tree::Kind::kScalar) {
    Tree file = vehicle_file(*n, source, "nominal_vehicle", directory);
    *n = std::move(*file.find(vehicle));  // its thrusters are not the nominal model's
  }
}

// A law.type external refused unless the caller supplies it (limits.external_laws). Each
// plugin law's library made absolute (a file's path relative to `directory`, an
// override's to the working directory) and checked against the command line's allowed plugins.
void resolve_plugins(ResolvedScenario& r, const std::string& directory, const WorkLimits& limits) {
  for (NamedController& c : r.scenario.controllers) {
    if (c.parameters.law_type == LawType::external && !limits.external_laws) {
      const std::string key = "controllers." + c.name + ".law.type";
      const auto at = r.origins.find(key);
      throw ScenarioError(location(at != r.origins.end() ? at->second : Origin{}, r.source) + ": " +
                          key +
                          ": external is a law the host program supplies (Python's "
                          "rovsmc.simulate, rovsmc.study or rovsmc.tune with controller=...; "
                          "docs/python.md), and the command line has none; run it from Python");
    }
    if (c.parameters.law_type != LawType::plugin) continue;
    const std::string key = "controllers." + c.name + "." + std::string(kPluginLibrary.key);
    const auto at = r.origins.find(key);
    const Origin origin = at != r.origins.end() ? at->second : Origin{};
    fs::path library(c.parameters.plugin.library);
    if (library.is_relative() && origin.kind == Origin::Kind::kFile && !directory.empty()) {
      library = fs::path(directory) / library;
    }
    std::error_code error;
    const fs::path absolute = fs::absolute(library, error);
    if (!error) library = absolute.lexically_normal();
    c.parameters.plugin.library = library.string();
    const std::vector<fs::path> allowed(limits.allowed_plugins.begin(),
                                        limits.allowed_plugins.end());
    const std::string where = location(origin, r.source) + ": " + key;
    if (!plugin_allowed(library, allowed)) {
      throw ScenarioError(plugin_refusal_message(where, library));
    }
    // Loaded once now (its symbols, ABI version and create with the parameters), so that a
    // broken plugin is a bad input named here, not a failure in the middle of a study.
    try {
      const ClosedLoopParameters loop = r.scenario.loop_for(c);
      const Thrusters thrusters(loop.thrusters);
      (void)PluginController::load(
          library, c.parameters.plugin.parameters,
          plugin_vehicle(VehicleModel(nominal_parameters(loop)), thrusters.count()),
          controller_period(loop, r.scenario.simulation.step), c.parameters.plugin.update);
    } catch (const PluginError& e) {
      throw ScenarioError(where + ": " + e.what());
    }
  }
}

// The tree with its vehicle files (relative to `directory`) and the overrides applied in order;
// an override that names a vehicle (relative to the working directory) splices it in at once,
// so that later overrides edit it.
ResolvedScenario resolve_tree(Tree root, std::string_view source, const std::string& directory,
                              const std::vector<std::string>& overrides, bool seed_controllers,
                              const WorkLimits& limits) {
  Tree changes;
  splice_vehicles(root, source, directory, changes, /*from_file=*/true);
  for (const std::string& o : overrides) {
    apply_override(root, o, seed_controllers);
    splice_vehicles(root, source, "", changes, /*from_file=*/false);
  }
  ResolvedScenario r = read_resolved(root, source, limits);
  r.overrides = overrides;
  resolve_plugins(r, directory, limits);
  return r;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const WorkLimits& limits) {
  const std::string text = read_limited(path, "scenario");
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
  return parse_scenario_in(yaml_text, source_name, fs::path(source_name).parent_path().string(),
                           overrides, limits);
}

Scenario parse_scenario_in(const std::string& yaml_text, const std::string& source_name,
                           const std::string& directory, const std::vector<std::string>& overrides,
                           const WorkLimits& limits) {
  return resolve_tree(load_tree(yaml_text, source_name, Origin::Kind::kFile), source_name,
                      directory, overrides, /*seed_controllers=*/true, limits)
      .scenario;
}

Scenario default_scenario_with(const std::vector<std::string>& overrides,
                               const WorkLimits& limits) {
  return detail::resolve_scenario("", "", overrides, limits).scenario;
}

detail::ResolvedScenario detail::resolve_scenario(const std::string& yaml_text,
                                                  const std::string& source_name,
                                                  const std::vector<std::string>& overrides,
                                                  const WorkLimits& limits) {
  if (source_name.empty()) {
    return resolve_tree(load_tree(default_scenario_yaml(), kDefaultSource, Origin::Kind::kDefault),
                        kDefaultSource, "", overrides, /*seed_controllers=*/false, limits);
  }
  return resolve_tree(load_tree(yaml_text, source_name, Origin::Kind::kFile), source_name,
                      fs::path(source_name).parent_path().string(), overrides,
                      /*seed_controllers=*/true, limits);
}

}  // namespace rovsmc
