// The paper's three observer-controller pairs (Table II) as parameter presets of the single
// observer and the single control law.
#pragma once

#include <optional>
#include <string_view>

#include "rovsmc/control_law.hpp"
#include "rovsmc/observer.hpp"

namespace rovsmc {

/// One output-feedback controller: an observer and a control law.
struct ControllerParameters {
  ObserverParameters observer;
  ControlLawParameters law;
};

/// ANTSMC: adaptive gamma2 (ASMO, eq. 36) and adaptive K, k1 = k2 = 1, alpha = 9/7.
ControllerParameters antsmc_preset();
/// NTSMC (eq. 63): fixed gamma2 = 3 (SMO, eq. 62), fixed K = 3, k1 = k2 = 0, alpha = 9/7.
ControllerParameters ntsmc_preset();
/// SMC (eq. 64): as NTSMC with alpha = 1.
ControllerParameters smc_preset();

/// The preset named "antsmc", "ntsmc" or "smc", or nothing.
std::optional<ControllerParameters> preset(std::string_view name);

}  // namespace rovsmc
