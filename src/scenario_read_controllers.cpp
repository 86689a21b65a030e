// The scenario reader's controllers (scenario_reader.hpp): each named controller, its preset,
// its observer and law fields, its sampling, its open-loop keys and its switching gains.
#include <algorithm>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "excitation_fields.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_reader.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

namespace {

constexpr std::array<std::string_view, kPresetNames.size()> kPresets = names_of(kPresetNames);
constexpr std::array<std::string_view, 5> kGainKeys = {
    kGainAdaptive.key, kGainRate.key, kGainLeakage.key, kGainInitial.key, kGainValue.key};

bool valid_controller_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// Whether the controller's node gives law.type external (the host's law).
bool names_external_law(const Tree& node) {
  const Tree* law = node.find("law");
  const Tree* type = law != nullptr ? law->find("type") : nullptr;
  return type != nullptr && type->kind == Tree::Kind::kScalar &&
         type->scalar == name(LawType::external);
}

}  // namespace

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

// A controller: `preset`, the observer and law fields and the sampling fields.
NamedController Reader::read_controller(const Key& key, const Tree& node) {
  const std::string path = join("controllers", key.name);
  if (!valid_controller_name(key.name)) {
    fail(key.origin, path, "'" + key.name + "' is not a valid controller name",
         "letters, digits, '_' and '-' (the name becomes part of file names)");
  }
  NamedController c;
  c.name = key.name;
  std::vector<std::string_view> keys{
      kPresetKey,           kOpenLoopTau.key,        kOpenLoopThrust.key,
      kOpenLoopStart.key,   kOpenLoopExcitation.key, kPluginLibrary.key,
      kPluginParameters.key};
  for (std::string_view k : keys_of([&](auto& a) { fields(a, c.parameters); })) keys.push_back(k);
  for (std::string_view k : keys_of([&](auto& a) { fields(a, c.sampling); })) keys.push_back(k);
  check_keys(node, path, keys);

  // Missing keys come from the preset: `preset:`, else the controller's own name. Without
  // one, every key must be given; the first missing one is reported.
  std::optional<ControllerParameters> base;
  if (const Tree* p = node.find(kPresetKey)) {
    base = preset(name_in(*p, join(path, kPresetKey), kPresetKey, "a preset", kPresets));
  } else {
    base = preset(key.name);
    // A plugin (or the host's external law) is the whole law: its estimator keys (the observer
    // that runs beside it for the report) default to ntsmc's.
    if (!base && (node.find(kPluginLibrary.key) != nullptr || names_external_law(node))) {
      base = preset(PresetId::ntsmc);
    }
  }
  const MissingKey no_default = [&](const std::string& missing) {
    fail(key.origin, path,
         "'" + key.name + "' is not a preset name and has no 'preset' key, so " + missing +
             " has no default",
         std::string(kPresetKey) + ": " + std::string(names_text<kPresetNames>) +
             " (or give every observer and law key)");
  };
  if (base) c.parameters = *base;
  // A plugin's law key (law.update) is read with its law chosen (read_plugin checks law.type).
  if (node.find(kPluginLibrary.key) != nullptr) c.parameters.law_type = LawType::plugin;
  FieldReader parameters(*this, node, path, "", base ? nullptr : &no_default);
  fields(parameters, c.parameters);

  // Sampled-data controller (absent: continuous, as in the paper).
  for (const Field* f : {&kSamplingSubsteps, &kSamplingIntegrator}) {
    const Tree* n = node.find(f->key);
    if (n != nullptr && node.find(kSamplingRate.key) == nullptr) {
      const std::string k(f->key);
      fail(n->origin, join(path, k),
           k + " is given without rate_hz (a continuous controller has none)",
           k + " only with rate_hz");
    }
  }
  FieldReader sampling(*this, node, path, "", nullptr);
  fields(sampling, c.sampling);
  read_open_loop(node, path, c.parameters.open_loop);
  read_plugin(node, path, c.parameters);
  return c;
}

// A plugin law: `plugin: LIBRARY` (law.type plugin, given or implied) and its `parameters`, a
// map of names to a number or a list of numbers; or the host's (law.type external) with them. The
// path is made absolute and checked against the command line's allowed plugins later
// (scenario_files.cpp, resolve_plugins).
void Reader::read_plugin(const Tree& node, const std::string& path, ControllerParameters& c) {
  const Tree* library = node.find(kPluginLibrary.key);
  const Tree* parameters = node.find(kPluginParameters.key);
  const Tree* law = node.find("law");
  const Tree* type = law != nullptr && law->kind == Tree::Kind::kMap ? law->find("type") : nullptr;
  const std::string library_path = join(path, kPluginLibrary.key);
  if (c.law_type == LawType::external) {
    // The host's law (WorkLimits::external_laws): no library; the parameters as a plugin's.
    if (library != nullptr) {
      fail(library->origin, library_path,
           "law.type external takes no library (the host supplies the law)",
           "law.type plugin with plugin, or law.type external without");
    }
    if (type != nullptr) origins[join(path, "law.type")] = type->origin;
  } else if (library == nullptr) {
    if (c.law_type == LawType::plugin) {
      fail(type != nullptr ? type->origin : node.origin, library_path,
           "law.type plugin names no library",
           "plugin: PATH/TO/LIBRARY.so with law.type plugin (docs/plugins.md)");
    }
    if (parameters != nullptr) {
      fail(parameters->origin, join(path, kPluginParameters.key),
           "parameters are a plugin's or an external law's, and the law is neither",
           "plugin: PATH, or law.type external, with parameters");
    }
    return;
  } else {
    if (type != nullptr && c.law_type != LawType::plugin) {
      fail(type->origin, join(path, "law.type"),
           std::string("a plugin is given, and law.type is ") + name(c.law_type),
           "law.type plugin (or no law.type) with plugin");
    }
    c.law_type = LawType::plugin;
    if (c.plugin.update == PluginUpdate::continuous) {
      const Tree* update = law != nullptr ? law->find(kPluginUpdate.key) : nullptr;
      const std::string at = join(path, "law." + std::string(kPluginUpdate.key));
      if (const Tree* rate = node.find(kSamplingRate.key)) {
        fail(rate->origin, join(path, kSamplingRate.key),
             "rate_hz is given with law.update continuous (a continuous law has no rate)",
             "rate_hz with law.update sampled, or no rate_hz");
      }
      if (c.estimator != EstimatorType::sliding_mode && c.estimator != EstimatorType::ideal) {
        fail(update != nullptr ? update->origin : node.origin, at,
             std::string("law.update continuous runs on an estimator integrated with the plant, "
                         "and observer.type is ") +
                 name(c.estimator),
             "observer.type sliding_mode or ideal with law.update continuous");
      }
    }
    c.plugin.library = text(*library, library_path, "a path to a shared library");
    if (c.plugin.library.empty()) {
      fail(library->origin, library_path, "an empty path", "a path to a shared library");
    }
    origins[library_path] = library->origin;
  }
  c.plugin.parameters.clear();
  if (parameters == nullptr) return;
  const std::string p = join(path, kPluginParameters.key);
  if (parameters->kind != Tree::Kind::kMap) {
    fail(parameters->origin, p,
         "expected a map NAME: number or list, found " + describe(*parameters));
  }
  for (std::size_t i = 0; i < parameters->keys.size(); ++i) {
    const Key& k = parameters->keys[i];
    const Tree& v = parameters->children[i];
    const std::string at = join(p, k.name);
    PluginParameter out{k.name, {}};
    if (v.kind == Tree::Kind::kScalar) {
      out.values.push_back(number(v, at, kAnyFinite));
    } else if (v.kind == Tree::Kind::kList && !v.children.empty()) {
      for (std::size_t j = 0; j < v.children.size(); ++j) {
        out.values.push_back(number(v.children[j], at + "[" + std::to_string(j) + "]", kAnyFinite));
      }
    } else {
      fail(v.origin, at, "expected a number or a non-empty list of numbers, found " + describe(v));
    }
    c.plugin.parameters.push_back(std::move(out));
  }
}

// The open-loop keys: tau (per DOF) or thrust (a list, its length checked against the
// thrusters in check_open_loop), and start_time; only with preset: open_loop.
void Reader::read_open_loop(const Tree& node, const std::string& path, OpenLoopParameters& o) {
  for (const Field* f : {&kOpenLoopTau, &kOpenLoopThrust, &kOpenLoopStart, &kOpenLoopExcitation}) {
    const Tree* n = node.find(f->key);
    if (n != nullptr && !o.enabled) {
      const std::string k(f->key);
      fail(n->origin, join(path, k), k + " is an open-loop key", "preset: open_loop with " + k);
    }
  }
  if (!o.enabled) return;
  const Tree* tau = node.find(kOpenLoopTau.key);
  const Tree* thrust = node.find(kOpenLoopThrust.key);
  if (tau != nullptr && thrust != nullptr) {
    fail(thrust->origin, join(path, "thrust"), "both tau and thrust are given",
         "one of them: a body force tau (allocated) or the thruster commands thrust");
  }
  if (tau != nullptr) {
    o.tau = vec4(*tau, join(path, "tau"), kOpenLoopTau.rule);
    o.direct_thrust = false;
  }
  if (thrust != nullptr) {
    const std::string p = join(path, "thrust");
    if (thrust->kind != Tree::Kind::kList || thrust->children.empty() ||
        thrust->children.size() > static_cast<std::size_t>(kMaxThrusters)) {
      fail(thrust->origin, p,
           "expected a list of one number per thruster, found " + describe(*thrust));
    }
    o.thrust.setZero();
    o.thrust_count = static_cast<int>(thrust->children.size());
    for (int i = 0; i < o.thrust_count; ++i) {
      o.thrust[i] = number(thrust->children[static_cast<std::size_t>(i)],
                           p + "[" + std::to_string(i) + "]", kOpenLoopThrust.rule);
    }
    o.direct_thrust = true;
    origins[p] = thrust->origin;
  }
  if (const Tree* n = node.find(kOpenLoopStart.key)) {
    o.start_time = number(*n, join(path, "start_time"), kOpenLoopStart.rule);
  }
  if (const Tree* n = node.find(kOpenLoopExcitation.key)) {
    read_excitations(*n, join(path, kOpenLoopExcitation.key), tau != nullptr, o);
  }
}

namespace {

// The archive that lists every key an excitation may have (of any waveform and channel).
struct EveryExcitationKey : KeyList {
  static constexpr bool kEveryExcitationKey = true;
};

// "signal chirp, prbs and multisine": the waveforms that have `key`.
std::string owners_of(std::string_view key) {
  std::vector<std::string> owners;
  for (const Named<ExcitationSignal>& s : kExcitationSignals) {
    ExcitationParameters e;
    e.signal = s.value;
    const auto keys = keys_of([&](auto& a) { fields(a, e); });
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) owners.emplace_back(s.name);
  }
  std::string out;
  for (std::size_t i = 0; i < owners.size(); ++i) {
    if (i > 0) out += i + 1 == owners.size() ? " and " : ", ";
    out += owners[i];
  }
  return "signal " + out;
}

}  // namespace

// An open-loop controller's excitations: 1..kMaxExcitations maps of fields(ExcitationParameters),
// all on DOF of tau or all on thrusters (which then commands the thrusters directly, from its
// `thrust` or zero), each waveform's keys only (a key of another is refused, naming its owners).
void Reader::read_excitations(const Tree& n, const std::string& p, bool tau_given,
                              OpenLoopParameters& o) {
  const std::string count = "1 to " + std::to_string(kMaxExcitations) +
                            " excitations, each a map of signal, channel, amplitude, duration, ...";
  if (n.kind != Tree::Kind::kList || n.children.empty()) {
    fail(n.origin, p,
         n.kind == Tree::Kind::kList ? "no excitations"
                                     : "expected a list of excitations, found " + describe(n),
         count);
  }
  if (n.children.size() > static_cast<std::size_t>(kMaxExcitations)) {
    fail(n.origin, p, std::to_string(n.children.size()) + " excitations", count);
  }
  EveryExcitationKey list;
  const ExcitationParameters defaults;
  fields(list, defaults);
  const std::vector<std::string_view>& every = list.keys;
  bool on_thrusters = false;
  bool on_dof = false;
  for (std::size_t i = 0; i < n.children.size(); ++i) {
    const Tree& entry = n.children[i];
    const std::string ep = p + "[" + std::to_string(i) + "]";
    if (entry.kind != Tree::Kind::kMap) {
      fail(entry.origin, ep,
           "expected an excitation (a map of signal, channel, ...), found " + describe(entry));
    }
    for (const Field* f : {&kExcitationSignalField, &kExcitationAmplitude, &kExcitationDuration}) {
      if (entry.find(f->key) == nullptr) {
        fail(entry.origin, join(ep, f->key), "missing", std::string(f->meaning));
      }
    }
    const Tree* channel = entry.find(kExcitationChannel.key);
    const Tree* thruster = entry.find(kExcitationThruster.key);
    if ((channel == nullptr) == (thruster == nullptr)) {
      fail(entry.origin, ep, channel ? "both channel and thruster" : "neither channel nor thruster",
           "channel: a DOF (" + std::string(names_text<kDofNames>) +
               ") of tau, or thruster: one thruster's command (1..N)");
    }
    ExcitationParameters e;
    if (thruster != nullptr) {  // it decides which keys follow (fields(ExcitationParameters))
      e.thruster = static_cast<int>(
          number(*thruster, join(ep, kExcitationThruster.key), kExcitationThruster.rule));
    }
    FieldReader reader(*this, entry, ep, "", nullptr);
    fields(reader, e);  // the signal first: it decides the keys that follow
    const std::vector<std::string_view> chosen = keys_of([&](auto& a) { fields(a, e); });
    for (const Key& k : entry.keys) {
      const bool known = std::find(every.begin(), every.end(), k.name) != every.end();
      const bool used = std::find(chosen.begin(), chosen.end(), k.name) != chosen.end();
      if (known && !used) {
        fail(k.origin, join(ep, k.name),
             "'" + k.name + "' is a key of " + owners_of(k.name) + ", and this excitation is " +
                 name_of(kExcitationSignals, e.signal),
             "the keys of its signal, or another signal");
      }
    }
    check_keys(entry, ep, chosen);
    if (has_band(e.signal) && e.signal != ExcitationSignal::chirp && !(e.low_hz < e.high_hz) &&
        !(e.signal == ExcitationSignal::multisine && e.components == 1)) {
      fail(entry.key(kExcitationHigh.key) ? entry.key(kExcitationHigh.key)->origin : entry.origin,
           join(ep, kExcitationHigh.key),
           number_text(e.high_hz) + " is not above low_hz " + number_text(e.low_hz),
           "high_hz > low_hz");
    }
    if (e.signal == ExcitationSignal::prbs && prbs_order(e.low_hz, e.high_hz) > kMaxPrbsOrder) {
      fail(entry.origin, ep,
           "a PRBS of bit time 0.443 / high_hz that repeats no sooner than 1 / low_hz needs more "
           "than 4095 bits",
           "high_hz / low_hz <= " + number_text(4095.0 * kPrbsBitBandwidth));
    }
    (e.thruster > 0 ? on_thrusters : on_dof) = true;
    o.excitations[i] = e;
  }
  if (on_thrusters && on_dof) {
    fail(n.origin, p, "excitations on DOF of tau and on thrusters",
         "all on DOF (added to tau, allocated) or all on thrusters (the commands, not allocated)");
  }
  if (on_thrusters && tau_given) {
    fail(n.origin, p, "excitations on thrusters with tau",
         "thrust (the constant commands) with thruster excitations, or DOF excitations with tau");
  }
  if (on_dof && o.direct_thrust) {
    fail(n.origin, p, "excitations on DOF of tau with thrust",
         "tau with DOF excitations, or thruster excitations with thrust");
  }
  if (on_thrusters) o.direct_thrust = true;
  o.excitation_count = static_cast<int>(n.children.size());
  origins[p] = n.origin;
}

// A switching gain: a number or 4-list (fixed), or a map. In a map, `adaptive` defaults to the
// preset's; an adaptive gain needs rate and leakage (from the map, or the preset's when the
// preset's gain is adaptive too) and starts at `initial` (else the preset's adaptive initial
// value, else 0 as in Table II); a fixed gain stays at `value` or `initial` (else the preset's
// initial value), and ignores rate and leakage. `given` is null when the key is missing.
GainLaw Reader::read_gain(const Tree* given, const std::string& path,
                          const std::function<const GainLaw&(std::string_view)>& base) const {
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

}  // namespace rovsmc::detail
