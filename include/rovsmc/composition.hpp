// A controller as a composition of an estimator (what gives the velocity), a law (what turns
// position, velocity and reference into tau) and the allocation (thrusters.hpp), each chosen in
// the scenario (controllers.NAME.observer.type, controllers.NAME.law.type; docs/baselines.md).
// The paper's controllers are the composition sliding_mode + tsm: the observer of eqs. (36)/(62)
// (SMO with a fixed gamma2, ASMO with an adaptive one: one observer, two gain laws) and the law
// of eqs. (37)-(41) (SMC, NTSMC, ANTSMC: presets of one law). Every other composition is a
// discrete-time controller (composition_controller.hpp).
#pragma once

#include <array>

#include "rovsmc/names.hpp"

namespace rovsmc {

/// Where the law's velocity (and position estimate) comes from.
enum class EstimatorType : unsigned char {
  sliding_mode,  ///< the paper's observer, eqs. (36)/(62), integrated with the plant
  levant,        ///< Levant's robust exact differentiator per DOF (levant_differentiator.hpp)
  kalman,        ///< linear Kalman filter on the nominal model (kalman_estimator.hpp)
  ideal,         ///< the true velocity and the measured position: the upper bound
};

inline constexpr std::array<Named<EstimatorType>, 4> kEstimatorTypes{{
    {"sliding_mode", EstimatorType::sliding_mode},
    {"levant", EstimatorType::levant},
    {"kalman", EstimatorType::kalman},
    {"ideal", EstimatorType::ideal},
}};

/// The control law.
enum class LawType : unsigned char {
  tsm,     ///< the paper's (adaptive) terminal sliding-mode law, eqs. (37)-(41) (control_law.hpp)
  pid,     ///< ArduSub's cascaded PID (ardusub_pid.hpp)
  plugin,  ///< the user's own, a shared library (rovsmc_plugin.h, plugin_controller.hpp)
  /// the user's own, supplied by the host that runs the scenario (Python's controller=; an
  /// ExternalLaw); the command line has none and refuses it (WorkLimits::external_laws)
  external,
};

inline constexpr std::array<Named<LawType>, 4> kLawTypes{{
    {"tsm", LawType::tsm},
    {"pid", LawType::pid},
    {"plugin", LawType::plugin},
    {"external", LawType::external},
}};

/// Whether the law is an ExternalLaw (a plugin's library or the host's), with the parameters
/// controllers.NAME.parameters.
constexpr bool external_law(LawType type) {
  return type == LawType::plugin || type == LawType::external;
}

constexpr const char* name(EstimatorType type) {
  return name_of(kEstimatorTypes, type);
}
constexpr const char* name(LawType type) {
  return name_of(kLawTypes, type);
}
// The table of an enum's names, found by argument-dependent lookup (the archives' choice()).
constexpr const auto& names_table(EstimatorType) {
  return kEstimatorTypes;
}
constexpr const auto& names_table(LawType) {
  return kLawTypes;
}

}  // namespace rovsmc
