// The scenario writer: to_yaml (every key explicit, written with YAML::Emitter, the library's
// one YAML emitter) and the table of keys of docs/scenario-keys.md, both driven by the field
// lists (scenario_fields.hpp).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "excitation_fields.hpp"
#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_tree.hpp"

namespace rovsmc {

namespace {

using namespace detail;

// The shortest text of a 4-vector, for the key table: one number when the four are the same.
std::string vec4_text(const Vec4& v) {
  if (same_on_every_dof(v)) return number_text(v[0]);
  return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + ", " +
         number_text(v[3]) + "]";
}

std::string gain_text(const GainLaw& g) {
  if (!g.adaptive) return vec4_text(g.initial);
  return "{" + std::string(kGainAdaptive.key) + ": true, " + std::string(kGainRate.key) + ": " +
         vec4_text(g.rate) + ", " + std::string(kGainLeakage.key) + ": " + vec4_text(g.leakage) +
         ", " + std::string(kGainInitial.key) + ": " + vec4_text(g.initial) + "}";
}

// The archive that writes the fields into a YAML::Emitter: block maps, a 4-vector as one number
// or a flow list, an adaptive gain as a flow map, numbers in number_text's shortest form.
class FieldWriter {
 public:
  FieldWriter(YAML::Emitter& out, double step) : out_(out), step_(step) {}

  void number(const Field& f, double v) { key(f.key) << number_text(v); }
  void per_dof(const Field& f, const Vec4& v) {
    key(f.key);
    vec4(v);
  }
  void flag(const Field& f, bool v) { key(f.key) << (v ? "true" : "false"); }
  void integer(const Field& f, std::uint64_t v) { key(f.key) << std::to_string(v); }
  void count(const Field& f, int v) { key(f.key) << std::to_string(v); }
  void choice(const Field& f, Integrator v) { key(f.key) << name(v); }
  void choice(const Field& f, AllocationMethod v) { key(f.key) << name(v); }
  template <class T>
  void choice(const Field& f, T v) {
    key(f.key) << name_of(names_table(v), v);
  }
  // Only the chosen estimator's and law's keys are written.
  template <class Visit>
  void variant(const Field&, std::string_view which, std::string_view chosen, Visit&& visit) {
    if (which == chosen) visit(*this);
  }
  void per_thruster(const Field& f, const ThrustVector& v, int count) {
    key(f.key);
    if (count == 0) {
      out_ << number_text(v[0]);
      return;
    }
    out_ << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < count; ++i) out_ << number_text(v[i]);
    out_ << YAML::EndSeq;
  }
  void text(const Field& f, const std::string& v) { key(f.key) << v; }
  void vector3(const Field& f, const Vec3& v) {
    key(f.key) << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i) out_ << number_text(v[i]);
    out_ << YAML::EndSeq;
  }
  // Without meaning (and refused when read) next to a layout.
  void shortcut(const Field& f, double v, const std::vector<ThrusterSpec>& layout) {
    if (layout.empty()) number(f, v);
  }
  // One flow map per thruster, every key explicit.
  void layout(const Field& f, const ThrusterParameters& t) {
    if (t.layout.empty()) return;
    key(f.key) << YAML::BeginSeq;
    for (const ThrusterSpec& thruster : t.layout) {
      out_ << YAML::Flow << YAML::BeginMap;
      fields(*this, thruster);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  void gain(const Field& f, const GainLaw& g) {
    if (!g.adaptive) return per_dof(f, g.initial);
    key(f.key) << YAML::Flow << YAML::BeginMap;
    adaptive_gain_fields(*this, g);
    out_ << YAML::EndMap;
  }
  template <class Visit>
  void section(std::string_view name, Visit&& visit) {
    key(name) << YAML::BeginMap;
    visit(*this);
    out_ << YAML::EndMap;
  }
  void nominal_vehicle(std::string_view name, const ClosedLoopParameters& loop) {
    if (!loop.nominal_vehicle) return;
    out_ << YAML::Newline
         << YAML::Comment("The observer/controller model (nominal_scale is not used):");
    section(name, [&](auto& a) { fields(a, *loop.nominal_vehicle); });
  }
  void controllers(std::string_view name, const std::vector<NamedController>& list) {
    key(name) << YAML::BeginMap;
    for (const NamedController& c : list) {
      // Names are [A-Za-z0-9_-]+; the emitter quotes "null" and the like, a leading '-' is quoted
      // here (a plain "-x" key reads back the same, but stays quoted as it always was).
      out_ << YAML::Key;
      if (c.name.front() == '-') out_ << YAML::DoubleQuoted;
      out_ << c.name << YAML::Value << YAML::BeginMap;
      open_loop(c.parameters.open_loop);
      fields(*this, c.parameters);
      plugin(c.parameters);
      if (c.sampling.sampled() && !c.parameters.paper_composition()) {
        number(kSamplingRate, c.sampling.rate_hz);  // another composition: no kernel sub-steps
      } else if (c.sampling.sampled()) {            // continuous controllers have no rate_hz key
        ControllerSampling resolved = c.sampling;
        resolved.substeps = c.sampling.resolved_substeps(step_);
        fields(*this, resolved);
      }
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndMap;
  }

  // A plugin law's library and parameters, an external law's parameters (other controllers:
  // nothing).
  void plugin(const ControllerParameters& c) {
    if (!external_law(c.law_type)) return;
    if (c.law_type == LawType::plugin) {
      key(kPluginLibrary.key) << YAML::DoubleQuoted << c.plugin.library;
    }
    if (c.plugin.parameters.empty()) return;
    key(kPluginParameters.key) << YAML::BeginMap;
    for (const PluginParameter& p : c.plugin.parameters) {
      out_ << YAML::Key << p.name << YAML::Value;
      if (p.values.size() == 1) {
        out_ << number_text(p.values[0]);
        continue;
      }
      out_ << YAML::Flow << YAML::BeginSeq;
      for (double v : p.values) out_ << number_text(v);
      out_ << YAML::EndSeq;
    }
    out_ << YAML::EndMap;
  }

  // preset: open_loop with its force or commands and start time (other controllers: nothing).
  void open_loop(const OpenLoopParameters& o) {
    if (!o.enabled) return;
    key(kPresetKey) << name(PresetId::open_loop);
    if (o.direct_thrust) {
      if (o.thrust_count > 0) {  // else thruster excitations on zero commands
        key(kOpenLoopThrust.key) << YAML::Flow << YAML::BeginSeq;
        for (int i = 0; i < o.thrust_count; ++i) out_ << number_text(o.thrust[i]);
        out_ << YAML::EndSeq;
      }
    } else {
      key(kOpenLoopTau.key);
      vec4(o.tau);
    }
    key(kOpenLoopStart.key) << number_text(o.start_time);
    if (o.excitation_count == 0) return;
    key(kOpenLoopExcitation.key) << YAML::BeginSeq;
    for (int i = 0; i < o.excitation_count; ++i) {
      out_ << YAML::Flow << YAML::BeginMap;
      FieldWriter entry(out_, step_);
      fields(entry, o.excitations[static_cast<std::size_t>(i)]);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& key(std::string_view name) {
    return out_ << YAML::Key << std::string(name) << YAML::Value;
  }
  void vec4(const Vec4& v) {
    if (same_on_every_dof(v)) {
      out_ << number_text(v[0]);
      return;
    }
    out_ << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < kDof; ++i) out_ << number_text(v[i]);
    out_ << YAML::EndSeq;
  }

  YAML::Emitter& out_;
  double step_;  // simulation.step, for a sampled controller's resolved substeps
};

// The archive that writes one Markdown table row per key: key, unit, default, allowed.
class KeyTable {
 public:
  // An excitation's rows: every waveform's and channel's keys (scenario_fields.hpp).
  static constexpr bool kEveryExcitationKey = true;

  KeyTable(std::string& out, std::string prefix, bool from_preset)
      : out_(out), prefix_(std::move(prefix)), from_preset_(from_preset) {}

  // A default outside the allowed range (a sampled controller's rate_hz) means "not given".
  void number(const Field& f, double v) {
    if (!inherited_.empty()) return row(f, "`" + join(inherited_, f.key) + "`", range(f));
    row(f, f.rule.accepts(v) ? number_text(v) : "absent", range(f));
  }
  void per_dof(const Field& f, const Vec4& v) { row(f, vec4_text(v), range(f) + ", per DOF"); }
  void flag(const Field& f, bool v) { row(f, v ? "true" : "false", "true or false"); }
  void integer(const Field& f, std::uint64_t v) { row(f, std::to_string(v), range(f)); }
  void count(const Field& f, int v) {
    row(f, v == 0 ? "period / step" : std::to_string(v), range(f));
  }
  void choice(const Field& f, Integrator v) { row(f, name(v), range(f)); }
  void choice(const Field& f, AllocationMethod v) { row(f, name(v), range(f)); }
  template <class T>
  void choice(const Field& f, T v) {
    row(f, name_of(names_table(v), v), range(f));
  }
  // A variant's keys, each noted with the type that has them.
  template <class Visit>
  void variant(const Field& type, std::string_view which, std::string_view, Visit&& visit) {
    KeyTable sub(out_, prefix_, from_preset_);
    sub.variant_ = std::string(type.key) + ": " + std::string(which);
    visit(sub);
  }
  void per_thruster(const Field& f, const ThrustVector& v, int count) {
    row(f, count == 0 ? number_text(v[0]) : "", range(f) + ", one number or one per thruster");
  }
  // The keys of a layout's thruster: required, or the section's value (`inherited_`).
  void text(const Field& f, const std::string&) { row(f, "required", range(f)); }
  void vector3(const Field& f, const Vec3&) { row(f, "required", "3 finite numbers [x, y, z]"); }
  void shortcut(const Field& f, double v, const std::vector<ThrusterSpec>&) {
    row(f, number_text(v), range(f) + "; not with layout");
  }
  void layout(const Field& f, const ThrusterParameters&) {
    row(f, "none: eq. (7)'s five",
        "a list of 1 to " + std::to_string(kMaxThrusters) +
            " maps; B of rank 4 (surge, sway, heave and yaw actuated)");
    KeyTable sub(out_, join(join(prefix_, f.key), "NAME"), false);
    sub.inherited_ = prefix_;
    const ThrusterSpec thruster;
    fields(sub, thruster);
  }
  void gain(const Field& f, const GainLaw& g) {
    row(f, gain_text(g), range(f) + ", per DOF (fixed), or a map of the keys below");
    KeyTable sub(out_, join(prefix_, f.key), from_preset_);
    adaptive_gain_fields(sub, g);
    sub.per_dof(kGainValue, g.initial);
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    KeyTable sub(out_, join(prefix_, key), from_preset_);
    visit(sub);
  }
  void nominal_vehicle(std::string_view key, const ClosedLoopParameters&) {
    out_ += "| `" + join(prefix_, key) +
            ".*` | | nominal_scale x vehicle | the keys of `vehicle` | the nominal model itself "
            "(then nominal_scale stays at its default); or a vehicle file's name or path |\n";
  }
  void controllers(std::string_view key, const std::vector<NamedController>& list) {
    const std::string prefix = join(prefix_, key) + ".NAME";
    out_ += "| `" + prefix + ".preset` | | NAME | " + std::string(names_text<kPresetNames>) +
            " | " + "the preset that gives the missing keys |\n";
    const OpenLoopParameters none;
    KeyTable open_loop(out_, prefix, false);
    open_loop.row(kOpenLoopTau, "0", range(kOpenLoopTau));
    open_loop.row(kOpenLoopThrust, "", "N numbers (instead of tau)");
    open_loop.row(kOpenLoopStart, number_text(none.start_time), range(kOpenLoopStart));
    open_loop.row(kOpenLoopExcitation, "",
                  "a list of maps of the keys below (entry I: excitation[I].KEY)");
    KeyTable excitation(out_, join(join(prefix, kOpenLoopExcitation.key), "*"), false);
    const ExcitationParameters one;
    fields(excitation, one);
    open_loop.row(kPluginLibrary, "", "a path (absolute, or relative to the scenario's directory)");
    open_loop.row(kPluginParameters, "", "a map of names to a number or a list of numbers");
    KeyTable sub(out_, prefix, true);
    fields(sub, list.front().parameters);
    KeyTable sampling(out_, prefix, false);
    const ControllerSampling continuous;
    fields(sampling, continuous);
  }

 private:
  // Markdown table cells cannot hold a bare '|'.
  static std::string cell(std::string_view text) {
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  }
  static std::string range(const Field& f) {
    const std::string allowed = allowed_text(f.rule, f.key);
    return allowed.empty() ? "any finite number" : allowed;
  }
  void row(const Field& f, const std::string& value, const std::string& allowed) {
    out_ += "| `" + join(prefix_, f.key) + "` | " + std::string(f.unit) + " | " +
            (from_preset_ ? "preset" : value) + " | " + allowed + " | " +
            (variant_.empty() ? "" : "(" + variant_ + ") ") + cell(f.meaning) + " |\n";
  }

  std::string& out_;
  std::string prefix_;
  bool from_preset_;
  std::string inherited_;  // a layout's thruster: its numbers default to this section's
  std::string variant_;    // "type: levant": the variant whose keys these are
};

}  // namespace

std::string to_yaml(const Scenario& s) {
  YAML::Emitter out;
  out << YAML::Comment(
      "Resolved rovsmc scenario: every key explicit, numbers in shortest round-trip form.");
  out << YAML::BeginMap;
  FieldWriter writer(out, s.simulation.step);
  fields(writer, s);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string scenario_keys_markdown() {
  std::string out =
      "# Scenario keys\n\n"
      "Generated by `rovsmc scenario --keys` from the field lists in src/scenario_fields.hpp; "
      "do not edit\n(tests/test_scenario.cpp fails when this file is stale). Every key is "
      "optional and takes the\ndefault shown, which is also the value in scenarios/paper.yaml. "
      "Per-DOF values are one number\nfor all four DOF or a list of four; numbers may be "
      "fractions such as 9/7. A controller's\nobserver and law keys default to its preset's "
      "values (Table II). Relations between keys\n(step <= duration, multiples of the step, "
      "a positive-definite inertia, ...) are checked\nafter the keys; see README.md. `vehicle` and "
      "`nominal_vehicle` may name a vehicle file instead\n(`vehicle: bluerov2_heavy`, or a path; "
      "see docs/vehicles.md). A layout's thruster is a map in\nthe list `thrusters.layout`, and is "
      "named by its name in --set and studies\n(`--set thrusters.layout.NAME.max_forward=2`).\n\n"
      "| key | unit | default | allowed | meaning |\n"
      "|---|---|---|---|---|\n";
  KeyTable table(out, "", false);
  const Scenario defaults = default_scenario();
  fields(table, defaults);
  return out;
}

}  // namespace rovsmc
