// The scenario schema, internal (not installed): every parameter struct a scenario holds lists
// its fields once here -- YAML key, unit, allowed range (with its message) and meaning; the
// default is the struct's in-class default -- in the spirit of Drake's Serialize(Archive*).
// One list drives reading (scenario_reader.hpp), writing (scenario_writer.cpp), the unknown-key
// did-you-mean, the checks of values built in C++ (RangeCheck: the kernel's validate(), the
// sensor's sensor_problem(), the C API), the study's key lookup (study_key_lookup.cpp), the
// typed path setter of studies (scenario_set.cpp) and docs/scenario-keys.md (`rovsmc scenario
// --keys`).
//
// `fields(archive, parameters)` calls, in file order, one archive operation per field:
//   number(Field, double&)            a scalar            per_dof(Field, Vec4&)  x, y, z, psi
//   flag(Field, bool&)                true or false       integer(Field, uint64&)  the seed
//   count(Field, int&)                substeps            choice(Field, Integrator&)
//   gain(Field, GainLaw&)             fixed or adaptive   section(key, visit)    a sub-map
//   text(Field, std::string&)         a thruster's name   vector3(Field, Vec3&)  [x, y, z]
//   choice(Field, AllocationMethod&)  pseudoinverse or wls
//   per_thruster(Field, ThrustVector&, int& count)  one number for all, or a list of N
//   shortcut(Field, double&, layout)  a number of the paper's eq. (7) shortcut, meaningless
//                                     (refused, not written) when `layout` is not empty
//   layout(Field, ThrusterParameters&) the thruster list, each entry fields(ThrusterSpec)
// and, for the whole scenario only, nominal_vehicle(key, loop) and controllers(key, list).
// `parameters` is const for the archives that only look (writer, validator, documentation).
// Adding a scalar key is one line in the struct's list (and its line in scenarios/paper.yaml).
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/thrusters.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

// ---------------------------------------------------------------------------------------------
// Allowed ranges: the one rule set of every entry point.

inline constexpr Rule kAnyFinite{[](double) { return true; }, ""};
inline constexpr Rule kPositive{[](double v) { return v > 0.0; }, "{} > 0"};
inline constexpr Rule kNonNegative{[](double v) { return v >= 0.0; }, "{} >= 0"};
inline constexpr Rule kNegative{[](double v) { return v < 0.0; }, "{} < 0"};
inline constexpr Rule kDamping{[](double v) { return v <= 0.0; },
                               "{} <= 0 (D(nu) is minus the damping derivatives and must be >= 0: "
                               "water dissipates energy, Property 1)"};
inline constexpr Rule kAlpha{
    [](double v) { return v == 1.0 || (v > 1.0 && v < 2.0); },
    "1 (SMC) or 1 < alpha < 2 (a terminal surface needs alpha inside (1, 2))"};
inline constexpr Rule kPhi{[](double v) { return v > 0.0 && v < 1.0; }, "0 < phi < 1"};
inline constexpr Rule kSubsteps{
    [](double v) { return v >= 1.0 && v <= 100000.0 && v == std::floor(v); },
    "an integer, 1 <= substeps <= 100000"};
inline constexpr Rule kAngle{[](double v) { return v > 0.0 && v < 90.0; }, "0 < angle_deg < 90"};
inline constexpr Rule kSeed{[](double) { return true; },
                            "an integer 0 <= seed <= 18446744073709551615"};
inline constexpr Rule kIntegratorName{[](double) { return true; }, names_text<kIntegrators>};
inline constexpr Rule kAllocationMethodName{[](double) { return true; },
                                            names_text<kAllocationMethods>};
inline constexpr Rule kAllocationWeight{[](double v) { return v >= 1e-6 && v <= 1e6; },
                                        "1e-6 <= {} <= 1e6"};
inline constexpr Rule kAllocationGamma{[](double v) { return v >= 1e-14 && v <= 1e6; },
                                       "1e-14 <= gamma <= 1e6 (> 0: a unique least-effort f)"};
inline constexpr Rule kAllocationIterations{
    [](double v) { return v >= 1.0 && v <= 10000.0 && v == std::floor(v); },
    "an integer, 1 <= max_iterations <= 10000"};
inline constexpr Rule kThrusterName{[](double) { return true; },
                                    "a name of letters, digits, '_' and '-', once in the layout"};

/// True when the four DOF hold the same bits (-0 and 0 differ): written as one number.
inline bool same_on_every_dof(const Vec4& v) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  return bits(v[0]) == bits(v[1]) && bits(v[0]) == bits(v[2]) && bits(v[0]) == bits(v[3]);
}

/// One field: its YAML key, unit ("" for a pure number), allowed range and meaning.
struct Field {
  std::string_view key;
  std::string_view unit;
  Rule rule;
  std::string_view meaning;
};

// A gain (observer.gamma2, law.gain) is a number or a list (fixed) or a map of these keys:
// k_dot = rate (-leakage k + |s|) from k(0) = initial.
inline constexpr Field kGainAdaptive{"adaptive", "", kAnyFinite, "adapted (true) or fixed"};
inline constexpr Field kGainRate{"rate", "", kPositive, "p, adaptation rate (adaptive only)"};
inline constexpr Field kGainLeakage{"leakage", "", kPositive, "eps, leakage (adaptive only)"};
inline constexpr Field kGainInitial{"initial", "", kNonNegative, "k(0); a fixed gain's value"};
inline constexpr Field kGainValue{"value", "", kNonNegative, "a fixed gain's value"};

/// The keys of an adaptive gain's map, in the order they are written: one list for the
/// writer, the key table and the study's key lookup (`value`, an alias of `initial` for a
/// fixed gain, is only read).
template <class A>
void adaptive_gain_fields(A& a, const GainLaw& g) {
  a.flag(kGainAdaptive, g.adaptive);
  a.per_dof(kGainRate, g.rate);
  a.per_dof(kGainLeakage, g.leakage);
  a.per_dof(kGainInitial, g.initial);
}

/// `S` is `T` or `const T`: one list serves the archives that write and those that look.
template <class S, class T>
concept either = std::same_as<std::remove_const_t<S>, T>;

/// The keys a list declares, in order (for the unknown-key check and its did-you-mean).
class KeyList {
 public:
  std::vector<std::string_view> keys;

  void number(const Field& f, const auto&) { keys.push_back(f.key); }
  void per_dof(const Field& f, const auto&) { keys.push_back(f.key); }
  void flag(const Field& f, const auto&) { keys.push_back(f.key); }
  void integer(const Field& f, const auto&) { keys.push_back(f.key); }
  void count(const Field& f, const auto&) { keys.push_back(f.key); }
  void choice(const Field& f, const auto&) { keys.push_back(f.key); }
  void gain(const Field& f, const auto&) { keys.push_back(f.key); }
  void text(const Field& f, const auto&) { keys.push_back(f.key); }
  void vector3(const Field& f, const auto&) { keys.push_back(f.key); }
  void per_thruster(const Field& f, const auto&, const auto&) { keys.push_back(f.key); }
  void shortcut(const Field& f, const auto&, const auto&) { keys.push_back(f.key); }
  void layout(const Field& f, const auto&) { keys.push_back(f.key); }
  void section(std::string_view key, const auto&) { keys.push_back(key); }
  void nominal_vehicle(std::string_view key, const auto&) { keys.push_back(key); }
  void controllers(std::string_view key, const auto&) { keys.push_back(key); }
};

/// The keys of the fields `visit` visits: keys_of([&](auto& a) { fields(a, value); }).
template <class Visit>
std::vector<std::string_view> keys_of(Visit&& visit) {
  KeyList list;
  visit(list);
  return std::move(list.keys);
}

/// The archive that checks values that did not come from a file (the kernel's parameters, a
/// sensor built in C++) against the lists' rules: `problem` is the first field out of range,
/// "a.b.key[i]", with what is wrong and what is allowed. Allocates only when it finds one.
class RangeCheck {
 public:
  struct Problem {
    std::string field;    // the key path, "[i]" for a DOF
    std::string problem;  // "-1 is out of range", "nan is not a finite number"
    std::string allowed;
  };
  std::optional<Problem> problem;

  void number(const Field& f, double v) { check(f, v, -1); }
  void per_dof(const Field& f, const Vec4& v) {
    for (int i = 0; i < kDof; ++i) check(f, v[i], i);
  }
  void flag(const Field&, bool) {}
  void integer(const Field&, std::uint64_t) {}
  // A layout's names and vectors are checked, with its rank, by layout_problem().
  void text(const Field&, const std::string&) {}
  void vector3(const Field&, const Vec3&) {}
  void shortcut(const Field& f, double v, const std::vector<ThrusterSpec>& layout) {
    if (layout.empty()) check(f, v, -1);
  }
  void layout(const Field&, const ThrusterParameters& t) {
    if (problem) return;
    if (const auto p = layout_problem(t)) problem = Problem{name(p->key), p->problem, p->allowed};
  }
  void count(const Field& f, int n) {
    if (!problem && !f.rule.accepts(static_cast<double>(n))) {
      problem =
          Problem{name(f.key), std::to_string(n) + " is out of range", allowed_text(f.rule, f.key)};
    }
  }
  void choice(const Field& f, Integrator i) {
    if (!problem && i != Integrator::rk4 && i != Integrator::euler) {
      problem = Problem{name(f.key), std::to_string(static_cast<int>(i)) + " is out of range",
                        "Integrator::rk4 or Integrator::euler"};
    }
  }
  void choice(const Field& f, AllocationMethod m) {
    if (!problem && m != AllocationMethod::pseudoinverse && m != AllocationMethod::wls) {
      problem = Problem{name(f.key), std::to_string(static_cast<int>(m)) + " is out of range",
                        "AllocationMethod::pseudoinverse or AllocationMethod::wls"};
    }
  }
  template <class T>
  void choice(const Field& f, T v) {
    if (!problem && *name_of(names_table(v), v) == '\0') {
      problem = Problem{name(f.key), std::to_string(static_cast<int>(v)) + " is out of range",
                        std::string(f.rule.allowed)};
    }
  }
  // The count against the layout: layout_problem().
  void per_thruster(const Field& f, const ThrustVector& v, int count) {
    if (!problem && (count < 0 || count > kMaxThrusters)) {
      problem = Problem{name(f.key), std::to_string(count) + " values",
                        "0 (one number for all) to " + std::to_string(kMaxThrusters)};
    }
    for (int i = 0; i < (count == 0 ? 1 : count) && i < kMaxThrusters; ++i) {
      check(f, v[i], count == 0 ? -1 : i);
    }
  }
  void gain(const Field& f, const GainLaw& g) {
    section(f.key, [&](RangeCheck& a) {
      a.per_dof(kGainInitial, g.initial);
      if (g.adaptive) {
        a.per_dof(kGainRate, g.rate);
        a.per_dof(kGainLeakage, g.leakage);
      }
    });
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    path_[static_cast<std::size_t>(depth_++)] = key;
    visit(*this);
    --depth_;
  }

 private:
  void check(const Field& f, double v, int dof) {
    if (problem || (std::isfinite(v) && f.rule.accepts(v))) return;
    std::string field = name(f.key);
    if (dof >= 0) field += "[" + std::to_string(dof) + "]";
    if (!std::isfinite(v)) {
      problem = Problem{field, number_text(v) + " is not a finite number", "a finite number"};
    } else {
      problem = Problem{field, number_text(v) + " is out of range", allowed_text(f.rule, f.key)};
    }
  }
  std::string name(std::string_view key) const {
    std::string out;
    for (int i = 0; i < depth_; ++i) (out += path_[static_cast<std::size_t>(i)]) += '.';
    return out += key;
  }

  std::array<std::string_view, 4> path_{};
  int depth_ = 0;
};

// ---------------------------------------------------------------------------------------------
// The lists, in file order.

/// The settings a run's metrics depend on, first in the simulation section's list: metrics.json's
/// `settings` block is written from this list (metrics_json.cpp), every one a number.
template <class A, either<SimulationSettings> S>
void metric_settings_fields(A& a, S& s) {
  a.number({"duration", "s", kPositive, "length of the run"}, s.duration);
  a.number({"step", "s", kPositive, "fixed RK4 step (Section IV)"}, s.step);
  a.number({"log_interval", "s", kPositive, "time between log rows, a multiple of step"},
           s.log_interval);
  a.number({"settling_time", "s", kNonNegative, "metrics after this time count as steady state"},
           s.settling_time);
  a.number({"convergence_band", "m, rad", kPositive, "|eta - eta_d| band for convergence time"},
           s.convergence_band);
  a.number({"observer_convergence_band", "m, rad", kPositive, "|eta - eta_hat| band"},
           s.observer_convergence_band);
}

template <class A, either<SimulationSettings> S>
void fields(A& a, S& s) {
  metric_settings_fields(a, s);
  a.number({"divergence_limit", "", kPositive, "a state component beyond this stops the run"},
           s.divergence_limit);
  a.flag({"log_commands", "", kAnyFinite,
          "append the thruster commands f1_cmd..fN_cmd (after the allocation) to the CSV"},
         s.log_commands);
  a.flag({"allocation_metrics", "", kAnyFinite,
          "report the allocation residual and iterations for the pseudo-inverse too (wls: "
          "always)"},
         s.allocation_metrics);
}

/// The keys and range of one Derivatives4 block (surge, sway, heave, yaw).
struct DerivativeKeys {
  std::array<std::string_view, kDof> names;
  std::string_view unit;      ///< of surge, sway and heave
  std::string_view yaw_unit;  ///< of yaw
  Rule rule;
  std::string_view meaning;
};

inline constexpr DerivativeKeys kAddedMass{
    {"X_udot", "Y_vdot", "Z_wdot", "N_rdot"},
    "kg",
    "kg m^2/rad",
    kAnyFinite,  // either sign: only M = m - X_udot, ... > 0 matters (a relation)
    "added mass"};
inline constexpr DerivativeKeys kLinearDamping{
    {"X_u", "Y_v", "Z_w", "N_r"}, "kg/s", "kg m^2/(s rad)", kDamping, "linear damping"};
inline constexpr DerivativeKeys kQuadraticDamping{
    {"X_uu", "Y_vv", "Z_ww", "N_rr"}, "kg/m", "kg m^2/rad^2", kDamping, "quadratic damping"};

template <class A, either<Derivatives4> D>
void fields(A& a, D& d, const DerivativeKeys& k) {
  a.number({k.names[0], k.unit, k.rule, k.meaning}, d.surge);
  a.number({k.names[1], k.unit, k.rule, k.meaning}, d.sway);
  a.number({k.names[2], k.unit, k.rule, k.meaning}, d.heave);
  a.number({k.names[3], k.yaw_unit, k.rule, k.meaning}, d.yaw);
}

// The plant (`vehicle`) and the nominal model (`nominal_vehicle`) take the same keys and ranges.
template <class A, either<VehicleParameters> V>
void fields(A& a, V& v) {
  a.number({"mass", "kg", kPositive, "m"}, v.mass);
  a.number({"weight", "N", kPositive, "W = m g"}, v.weight);
  a.number({"buoyancy", "N", kPositive, "W_B"}, v.buoyancy);
  a.number({"inertia_z", "kg m^2", kPositive, "I_z"}, v.inertia_z);
  a.section("added_mass", [&](auto& s) { fields(s, v.added_mass, kAddedMass); });
  a.section("linear_damping", [&](auto& s) { fields(s, v.linear_damping, kLinearDamping); });
  a.section("quadratic_damping",
            [&](auto& s) { fields(s, v.quadratic_damping, kQuadraticDamping); });
}

// The thrusters (thrusters.hpp): the paper's shortcut of eq. (7) -- angle_deg and lever_arm --
// or a `layout` list. max_forward, max_backward and time_constant are the paper's limits and
// lag, and with a layout the values of every thruster that does not give its own.
inline constexpr Field kThrusterAngle{"angle_deg", "deg", kAngle,
                                      "a, horizontal thrusters to the surge axis (eq. 7 only)"};
inline constexpr Field kThrusterLeverArm{"lever_arm", "m", kPositive,
                                         "L, yaw moment arm (eq. 7 only)"};
inline constexpr Field kMaxForward{"max_forward", "N", kPositive,
                                   "tau_fmax; with a layout, of each thruster without its own"};
inline constexpr Field kMaxBackward{"max_backward", "N", kNegative,
                                    "tau_bmax; with a layout, of each thruster without its own"};
inline constexpr Field kThrusterTimeConstant{
    "time_constant", "s", kPositive,
    "propeller lag T_thr (Section IV); with a layout, of each thruster without its own"};
inline constexpr Field kLayout{"layout", "", kAnyFinite,
                               "1 to 12 thrusters, each a map of the keys below, in place of "
                               "eq. (7)'s angle_deg and lever_arm"};
// One thruster of a layout; frame: body-fixed, x forward, y starboard, z down (Fossen, SNAME).
// name, position and direction are required.
template <class A, either<ThrusterSpec> T>
void fields(A& a, T& t) {
  a.text({"name", "", kThrusterName, "the thruster's name (--set thrusters.layout.NAME.KEY)"},
         t.name);
  a.vector3({"position", "m", kAnyFinite, "r = [x, y, z], a point on the line of thrust"},
            t.position);
  a.vector3({"direction", "", kAnyFinite,
             "d = [dx, dy, dz], thrust of a positive command; normalized, not zero"},
            t.direction);
  a.number(kMaxForward, t.max_forward);
  a.number(kMaxBackward, t.max_backward);
  a.number(kThrusterTimeConstant, t.time_constant);
}

// thrusters.allocation (allocation.hpp, docs/allocation.md): after the layout, whose length
// thrust_weights takes. A vehicle file need not give it (a choice of the run, like saturate).
inline constexpr std::string_view kAllocationSection = "allocation";
inline constexpr Field kAllocationMethod{
    "method", "", kAllocationMethodName,
    "pseudoinverse: clamp(B+ tau) (the paper); wls: bounded weighted least squares"};
template <class A, either<AllocationParameters> P>
void fields(A& a, P& p) {
  a.choice(kAllocationMethod, p.method);
  a.per_dof({"dof_weights", "", kAllocationWeight,
             "wls: W_tau of (X, Y, Z, N), the DOF kept first when the thrusters saturate"},
            p.dof_weights);
  a.per_thruster({"thrust_weights", "", kAllocationWeight,
                  "wls: W_f, one number for all or a list of one per thruster"},
                 p.thrust_weights, p.thrust_weight_count);
  a.number({"gamma", "", kAllocationGamma, "wls: weight of gamma |W_f f|^2 against the residual"},
           p.gamma);
  a.count({"max_iterations", "", kAllocationIterations,
           "wls: active-set iterations per solve; then the last feasible iterate"},
          p.max_iterations);
}

template <class A, either<ThrusterParameters> T>
void fields(A& a, T& t) {
  a.shortcut(kThrusterAngle, t.angle_deg, t.layout);
  a.shortcut(kThrusterLeverArm, t.lever_arm, t.layout);
  a.number(kMaxForward, t.max_forward);
  a.number(kMaxBackward, t.max_backward);
  a.number(kThrusterTimeConstant, t.time_constant);
  a.flag({"saturate", "", kAnyFinite, "clamp each command to [max_backward, max_forward]"},
         t.saturate);
  a.layout(kLayout, t);  // its thrusters take the limits above
  a.section(kAllocationSection, [&](auto& s) { fields(s, t.allocation); });
}

// `unit`: of the signal (the reference [m, rad], the disturbance [N, N m]).
template <class A, either<SineParameters> S>
void fields(A& a, S& s, std::string_view unit) {
  a.per_dof({"amplitude", unit, kAnyFinite, "offset + amplitude sin(2 pi frequency_hz t + phase)"},
            s.amplitude);
  a.per_dof({"frequency_hz", "Hz", kNonNegative, ""}, s.frequency_hz);
  a.per_dof({"phase", "rad", kAnyFinite, ""}, s.phase);
  a.per_dof({"offset", unit, kAnyFinite, ""}, s.offset);
}

template <class A, either<InitialConditions> I>
void fields(A& a, I& s) {
  a.per_dof({"eta", "m, rad", kAnyFinite, "earth-fixed position eta(0)"}, s.eta);
  a.per_dof({"nu", "m/s, rad/s", kAnyFinite, "body-fixed velocity nu(0)"}, s.nu);
  a.per_dof({"eta_hat", "m, rad", kAnyFinite, "observer's estimate eta_hat(0)"}, s.eta_hat);
  a.per_dof({"nu_hat", "m/s, rad/s", kAnyFinite, "observer's estimate nu_hat(0)"}, s.nu_hat);
}

// sensor_problem() (sensor.hpp) checks these ranges too, and the relations with the plant step.
template <class A, either<SensorParameters> S>
void fields(A& a, S& s) {
  a.per_dof({"noise_std", "m, rad", kNonNegative, "white Gaussian noise per sample, std"},
            s.noise_std);
  a.per_dof({"bias", "m, rad", kAnyFinite, "constant offset"}, s.bias);
  a.per_dof({"quantization", "m, rad", kNonNegative, "resolution; 0: none"}, s.quantization);
  a.number({"rate_hz",
            "Hz",
            {[](double v) { return v >= 0.0; }, "{} >= 0 (0: a sample every plant step)"},
            "samples per second, 1 / (n step)"},
           s.rate_hz);
  a.number({"latency", "s", kNonNegative, "from sampling to delivery, a multiple of step"},
           s.latency);
  a.integer({"seed", "", kSeed, "of the noise"}, s.seed);
}

// The ocean current's list (current_fields.hpp, included at the end).
template <class A, either<CurrentParameters> C>
void fields(A& a, C& c);

template <class A, either<ObserverParameters> O>
void fields(A& a, O& o) {
  a.per_dof({"gamma1", "m/s, rad/s", kPositive, "position injection gain"}, o.gamma1);
  a.gain({"gamma2", "N, N m", kNonNegative, "velocity injection gain"}, o.gamma2);
  a.number({"filter_time_constant", "s", kPositive,
            "equivalent-injection low-pass T_f, not in the paper"},
           o.filter_time_constant);
}

template <class A, either<ControlLawParameters> L>
void fields(A& a, L& l) {
  a.per_dof({"alpha", "", kAlpha, "surface exponent (9/7: NTSMC, 1: SMC)"}, l.alpha);
  a.per_dof({"beta", "", kPositive, "surface weight"}, l.beta);
  a.per_dof({"k1", "", kNonNegative, "linear reaching gain"}, l.k1);
  a.per_dof({"k2", "", kNonNegative, "power reaching gain"}, l.k2);
  a.per_dof({"phi", "", kPhi, "power reaching exponent"}, l.phi);
  a.per_dof({"boundary_layer", "", kNonNegative, "Delta of eq. (65); 0 switches with sgn(s)"},
            l.boundary_layer);
  a.gain({"gain", "m/s^2, rad/s^2", kNonNegative, "switching gain K"}, l.gain);
}

/// The fields of one variant of a choice (an estimator's keys, a law's): visited as they are by
/// every archive that has no variant(); an archive with one, a.variant(type, which, chosen,
/// visit) with the two names, decides (the writer writes the chosen variant only; the reader
/// refuses the keys of one not chosen; the key table notes which variant a key belongs to).
template <class A, class T, class Visit>
void variant(A& a, const Field& type, T chosen, T which, Visit&& visit) {
  if constexpr (requires { a.variant(type, "", "", visit); }) {
    a.variant(type, name_of(names_table(which), which), name_of(names_table(chosen), chosen),
              visit);
  } else {
    visit(a);
  }
}

// A controller's composition (composition.hpp): `type` chooses, and only the keys of the
// chosen estimator and law apply.
inline constexpr Rule kEstimatorTypeName{[](double) { return true; }, names_text<kEstimatorTypes>};
inline constexpr Rule kLawTypeName{[](double) { return true; }, names_text<kLawTypes>};
inline constexpr Field kEstimatorType{
    "type", "", kEstimatorTypeName,
    "the estimator: sliding_mode (SMO/ASMO by gamma2), Levant's differentiator, Kalman, ideal"};
inline constexpr Field kLawType{"type", "", kLawTypeName,
                                "the law: tsm (SMC/NTSMC/ANTSMC) or ArduSub's pid"};
// A plugin law's one key of its own (docs/plugins.md, "Sampled or continuous").
inline constexpr Rule kPluginUpdateName{[](double) { return true; }, names_text<kPluginUpdates>};
inline constexpr Field kPluginUpdate{
    "update", "", kPluginUpdateName,
    "sampled (rovsmc_plugin_update once per period, the command held; the default) or "
    "continuous (rovsmc_plugin_evaluate in every RK4 stage, as the paper's law)"};

// The other parts' lists (estimator_fields.hpp, ardusub_pid_fields.hpp, included at the end).
template <class A, either<LevantParameters> P>
void fields(A& a, P& p);
template <class A, either<KalmanParameters> P>
void fields(A& a, P& p);
template <class A, either<ArduSubPidParameters> P>
void fields(A& a, P& p);

template <class A, either<ControllerParameters> C>
void fields(A& a, C& c) {
  using enum EstimatorType;
  a.section("observer", [&](auto& s) {
    s.choice(kEstimatorType, c.estimator);
    variant(s, kEstimatorType, c.estimator, sliding_mode, [&](auto& v) { fields(v, c.observer); });
    variant(s, kEstimatorType, c.estimator, levant, [&](auto& v) { fields(v, c.levant); });
    variant(s, kEstimatorType, c.estimator, kalman, [&](auto& v) { fields(v, c.kalman); });
  });
  a.section("law", [&](auto& s) {
    s.choice(kLawType, c.law_type);
    variant(s, kLawType, c.law_type, LawType::tsm, [&](auto& v) { fields(v, c.law); });
    variant(s, kLawType, c.law_type, LawType::pid, [&](auto& v) { fields(v, c.pid); });
    // plugin: its update here; the library and its parameters are the controller's (below).
    variant(s, kLawType, c.law_type, LawType::plugin,
            [&](auto& v) { v.choice(kPluginUpdate, c.plugin.update); });
  });
}

// A plugin law's library and parameters (law.type plugin; docs/plugins.md): keys of the
// controller itself, as the open loop's are.
inline constexpr Field kPluginLibrary{
    name_of(kLawTypes, LawType::plugin), "", kAnyFinite,  // the key is the law it selects
    "law.type plugin: the shared library (relative to the scenario's directory); loaded only "
    "when the command line allows it (--allow-plugin PATH)"};
inline constexpr Field kPluginParameters{
    "parameters", "", kAnyFinite,
    "plugin: a map NAME: number or list of numbers, passed to its create"};

// A scenario's controller runs continuously unless it has rate_hz; substeps 0 is "period /
// simulation.step" (ControllerSampling::resolved_substeps).
inline constexpr Field kSamplingRate{"rate_hz", "Hz", kPositive,
                                     "sampled at this rate, the command held between samples"};
inline constexpr Field kSamplingSubsteps{"substeps", "", kSubsteps,
                                         "kernel sub-steps per period (only with rate_hz)"};
inline constexpr Field kSamplingIntegrator{"integrator", "", kIntegratorName,
                                           "the kernel's sub-step method (only with rate_hz)"};

template <class A, either<ControllerSampling> S>
void fields(A& a, S& s) {
  a.number(kSamplingRate, s.rate_hz);
  a.count(kSamplingSubsteps, s.substeps);
  a.choice(kSamplingIntegrator, s.integrator);
}

// The open-loop controller's keys (preset: open_loop only; OpenLoopParameters).
/// A controller's `preset` (kPresetNames): where its keys not given come from.
inline constexpr std::string_view kPresetKey = "preset";
inline constexpr Field kOpenLoopTau{"tau", "N, N m", kAnyFinite,
                                    "open_loop: constant body force (X, Y, Z, N), allocated"};
inline constexpr Field kOpenLoopThrust{
    "thrust", "N", kAnyFinite, "open_loop: constant commands f1..fN (a list of N), not tau"};
inline constexpr Field kOpenLoopStart{"start_time", "s", kNonNegative,
                                      "open_loop: the force or commands start then (zero before)"};

inline constexpr Field kOpenLoopExcitation{
    "excitation", "", kAnyFinite,
    "open_loop: a list of up to 8 signals added to tau or to the thrust commands (below)"};

/// The top-level scalar of a scenario: the nominal model is nominal_scale x vehicle.
inline constexpr Field kNominalScale{"nominal_scale", "", kPositive,
                                     "nominal model = nominal_scale x vehicle (Section IV: 0.8)"};

/// The whole scenario: its sections, the nominal model (nominal_vehicle, the keys of `vehicle`,
/// or nominal_scale) and the controllers map (each: preset, fields(ControllerParameters) and
/// fields(ControllerSampling)).
template <class A, either<Scenario> S>
void fields(A& a, S& s) {
  a.section("simulation", [&](auto& x) { fields(x, s.simulation); });
  a.section("vehicle", [&](auto& x) { fields(x, s.loop.plant); });
  a.section("thrusters", [&](auto& x) { fields(x, s.loop.thrusters); });
  a.number(kNominalScale, s.loop.nominal_scale);
  a.nominal_vehicle("nominal_vehicle", s.loop);
  a.section("reference", [&](auto& x) { fields(x, s.loop.reference, "m, rad"); });
  a.section("disturbance", [&](auto& x) { fields(x, s.loop.disturbance, "N, N m"); });
  a.section("initial", [&](auto& x) { fields(x, s.initial); });
  a.section("sensor", [&](auto& x) { fields(x, s.loop.sensor); });
  a.section("current", [&](auto& x) { fields(x, s.loop.current); });
  a.controllers("controllers", s.controllers);
}

/// The deployable kernel (sampled_controller.hpp), checked by validate() with the same rules.
template <class A, either<SampledControllerParameters> K>
void fields(A& a, K& k) {
  a.section("nominal_vehicle", [&](auto& s) { fields(s, k.nominal_vehicle); });
  a.section("thrusters", [&](auto& s) { fields(s, k.thrusters); });
  a.section("controller", [&](auto& s) { fields(s, k.controller); });
  a.number({"period", "s", {[](double v) { return v > 0.0; }, "period > 0 [s]"}, "T"}, k.period);
  a.count({"substeps", "", kSubsteps, "N"}, k.substeps);
  a.choice({"integrator", "", kIntegratorName, ""}, k.integrator);
}

}  // namespace rovsmc::detail

// The lists of the other compositions' parts (composition.hpp) and of the ocean current, which
// read this file's rules: at the end, so that either header may be included first.
#include "ardusub_pid_fields.hpp"  // IWYU pragma: export
#include "current_fields.hpp"      // IWYU pragma: export
#include "estimator_fields.hpp"    // IWYU pragma: export
