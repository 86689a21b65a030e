// The switches of a closed loop's configuration that a body of its right-hand side is compiled
// for, and the descriptor that names them.
//
// Every switch of the controller is a run-time value: RunTime, the default of every template
// below, reads each one where it is used, and covers every configuration (the general body). In
// a run those reads and the branches after them cost about a tenth of each RK4 stage, so a
// ClosedLoop computes its Configuration once, when it is built, and simulate() runs it in the
// body compiled for it, Compiled<...> (src/simulation_loop.hpp: one generic dispatch over the
// switches below): the same operations in the same order on the same values, so the same bits
// (tests/test_compiled_configuration.cpp runs both), without the switches and with the
// constants folded in. The switches that cost a branch or a table but no separate code are
// values in every body: a boundary layer (sat(s / Delta) where 1 / Delta > 0, else sgn(s)) and
// whether a gain adapts (its rate masked to zero when fixed).
#pragma once

#include <cstddef>
#include <iterator>
#include <utility>

#include "rovsmc/allocation.hpp"
#include "rovsmc/preset_names.hpp"

namespace rovsmc {

/// The body of the control law (ControlLaw::form): the paper's three presets with their
/// exponents compiled in (Table II: alpha = 9/7 and phi = 3/7; NTSMC and SMC without the power
/// term; SMC with alpha = 1), or general (the exponents read at run time).
enum class LawForm : unsigned char { general, antsmc, ntsmc, smc };

/// "general", or the preset's name (preset_names.hpp).
constexpr const char* name(LawForm form) {
  switch (form) {
    case LawForm::antsmc:
      return name(PresetId::antsmc);
    case LawForm::ntsmc:
      return name(PresetId::ntsmc);
    case LawForm::smc:
      return name(PresetId::smc);
    case LawForm::general:
      break;
  }
  return "general";
}

/// The thruster counts a body is compiled for: the per-thruster products and loops run over
/// the leading `bucket` entries (those past the count are zero): 4 (1 to 4 thrusters), 5 (the
/// paper's vehicle), 6, 8 (7 and 8: the BlueROV2 Heavy) and 12 (9 to kMaxThrusters).
inline constexpr int kThrusterBuckets[] = {4, 5, 6, 8, 12};

/// The bucket of `count` thrusters (1 <= count <= kMaxThrusters).
constexpr int thruster_bucket(int count) {
  return count <= 4 ? 4 : count <= 6 ? count : count <= 8 ? 8 : 12;
}

namespace detail {
/// The one dispatch from run-time values to template arguments: f.template operator()<V>() for
/// the V of `Values` that equals `value`; false when none does.
template <auto... Values, class F>
bool with_constant(decltype((Values, ...)) value, F&& f) {
  return ((value == Values && (f.template operator()<Values>(), true)) || ...);
}

/// with_constant over kThrusterBuckets.
template <class F>
bool with_thruster_bucket(int bucket, F&& f) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return with_constant<kThrusterBuckets[I]...>(bucket, f);
  }
  (std::make_index_sequence<std::size(kThrusterBuckets)>{});
}
}  // namespace detail

/// The configuration a closed loop runs in, computed once when it is built
/// (ClosedLoop::configuration()), and the body a run took (SimulationResult::body).
struct Configuration {
  /// Whether a compiled body covers it: a continuous controller of one of the paper's law
  /// forms in closed loop, or any sampled-data controller (the loop then integrates the plant
  /// alone; the kernel has its own bodies). false: the general body, RunTime.
  bool compiled = false;
  bool sampled = false;  ///< the sampled-data kernel (ControllerSampling), else continuous
  LawForm form = LawForm::general;
  AllocationMethod allocation = AllocationMethod::pseudoinverse;
  int thruster_bucket = 5;  ///< thruster_bucket(count)
  bool sensor = false;      ///< a non-ideal sensor: the controller sees its held reading

  bool operator==(const Configuration&) const = default;
};

/// Nothing known at compile time: every switch read at run time.
struct RunTime {
  static constexpr bool kKnown = false;
  static constexpr LawForm kForm = LawForm::general;
  static constexpr AllocationMethod kAllocation = AllocationMethod::pseudoinverse;  // unused
  static constexpr int kThrusters = 0;    ///< 0: the bucket of Thrusters::count() at run time
  static constexpr bool kSensor = false;  // unused
};

/// A continuous closed-loop controller (not open loop) of the law form `Form` (not general),
/// the allocation `Allocation`, a thruster count in the bucket `Bucket` and the ideal sensor
/// (the true eta of every stage) or another one (`Sensor`: its reading held over a step).
template <LawForm Form, AllocationMethod Allocation, int Bucket, bool Sensor>
struct Compiled {
  static_assert(Form != LawForm::general);
  static constexpr bool kKnown = true;
  static constexpr LawForm kForm = Form;
  static constexpr AllocationMethod kAllocation = Allocation;
  static constexpr int kThrusters = Bucket;
  static constexpr bool kSensor = Sensor;
};

}  // namespace rovsmc
