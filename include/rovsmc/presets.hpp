// The paper's three observer-controller pairs (Table II) as parameter presets of the single
// observer and the single control law, and the baseline compositions (composition.hpp): pid,
// ArduSub's cascade on a Kalman filter.
#pragma once

#include <optional>
#include <string_view>

#include "rovsmc/ardusub_pid.hpp"
#include "rovsmc/composition.hpp"
#include "rovsmc/control_law.hpp"
#include "rovsmc/excitation.hpp"
#include "rovsmc/kalman_estimator.hpp"
#include "rovsmc/levant_differentiator.hpp"
#include "rovsmc/observer.hpp"
#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/preset_names.hpp"

namespace rovsmc {

/// An open-loop controller, for model checks against tank tests (docs/vehicles.md) and the
/// excitation of an identification run (docs/identification.md): from start_time on, a
/// constant body force `tau` (allocated like any tau) or, with `direct_thrust`, the constant
/// thruster commands `thrust` (clamped to the limits when the thrusters saturate); zero
/// before; plus the `excitations` (excitation.hpp), each on one DOF of tau or, with
/// direct_thrust, on one thruster. Neither the law nor the observer runs: the estimates and
/// the gains keep their initial values and the sliding variable is zero.
struct OpenLoopParameters {
  bool enabled = false;
  bool direct_thrust = false;                  ///< `thrust` instead of `tau`
  Vec4 tau = Vec4::Zero();                     ///< [N, N m], body frame (X, Y, Z, N)
  ThrustVector thrust = ThrustVector::Zero();  ///< [N], one per thruster, zero past N
  int thrust_count = 0;                        ///< values given in `thrust` (N when used)
  double start_time = 0.0;                     ///< [s]
  /// The first excitation_count are added to tau (DOF channels) or to thrust (thruster
  /// channels, with direct_thrust).
  std::array<ExcitationParameters, kMaxExcitations> excitations{};
  int excitation_count = 0;
};

/// One output-feedback controller: an estimator and a control law (or, in open loop, neither).
/// `estimator` and `law_type` choose the composition; each part's parameters are used only when
/// it is chosen (the paper's: sliding_mode + tsm, `observer` and `law`).
struct ControllerParameters {
  EstimatorType estimator = EstimatorType::sliding_mode;
  ObserverParameters observer;  ///< sliding_mode
  LevantParameters levant;      ///< levant
  KalmanParameters kalman;      ///< kalman (its period is the controller's: composition)
  LawType law_type = LawType::tsm;
  ControlLawParameters law;      ///< tsm
  ArduSubPidParameters pid;      ///< pid (its output scale is set from the thrusters)
  PluginLawParameters plugin;    ///< plugin: the library and its parameters
  OpenLoopParameters open_loop;  ///< off, except in the open_loop preset

  /// The paper's composition (sliding_mode + tsm), which runs in the continuous loop, the
  /// compiled bodies and the sampled kernel; every other one is a discrete controller.
  bool paper_composition() const {
    return estimator == EstimatorType::sliding_mode && law_type == LawType::tsm;
  }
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
/// ArduSub's cascaded PID with its Sub defaults on a Kalman filter (what a BlueROV2 flies: an
/// EKF's velocity into AC_PosControl), at ArduSub's 400 Hz.
ControllerParameters pid_preset();

/// The preset's parameters.
ControllerParameters preset(PresetId id);
/// The preset called `name` (kPresetNames), or nothing.
std::optional<ControllerParameters> preset(std::string_view name);

}  // namespace rovsmc
