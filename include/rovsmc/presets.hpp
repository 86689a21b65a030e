// The paper's three observer-controller pairs (Table II) as parameter presets of the single
// observer and the single control law.
#pragma once

#include <optional>
#include <string_view>

#include "rovsmc/control_law.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/preset_names.hpp"

namespace rovsmc {

/// An open-loop controller, for model checks against tank tests (docs/vehicles.md): from
/// start_time on, a constant body force `tau` (allocated like any tau) or, with
/// `direct_thrust`, the constant thruster commands `thrust` (clamped to the limits when the
/// thrusters saturate); zero before. Neither the law nor the observer runs: the estimates and
/// the gains keep their initial values and the sliding variable is zero.
struct OpenLoopParameters {
  bool enabled = false;
  bool direct_thrust = false;                  ///< `thrust` instead of `tau`
  Vec4 tau = Vec4::Zero();                     ///< [N, N m], body frame (X, Y, Z, N)
  ThrustVector thrust = ThrustVector::Zero();  ///< [N], one per thruster, zero past N
  int thrust_count = 0;                        ///< values given in `thrust` (N when used)
  double start_time = 0.0;                     ///< [s]
};

/// One output-feedback controller: an observer and a control law (or, in open loop, neither).
struct ControllerParameters {
  ObserverParameters observer;
  ControlLawParameters law;
  OpenLoopParameters open_loop;  ///< off, except in the open_loop preset
};

/// ANTSMC: adaptive gamma2 (ASMO, eq. 36) and adaptive K, k1 = k2 = 1, alpha = 9/7.
ControllerParameters antsmc_preset();
/// NTSMC (eq. 63): fixed gamma2 = 3 (SMO, eq. 62), fixed K = 3, k1 = k2 = 0, alpha = 9/7.
ControllerParameters ntsmc_preset();
/// SMC (eq. 64): as NTSMC with alpha = 1.
ControllerParameters smc_preset();

/// Open loop (OpenLoopParameters, enabled) with a zero force; the observer and law parameters
/// are NTSMC's, unused.
ControllerParameters open_loop_preset();

/// The preset's parameters.
ControllerParameters preset(PresetId id);
/// The preset called `name` (kPresetNames), or nothing.
std::optional<ControllerParameters> preset(std::string_view name);

}  // namespace rovsmc
