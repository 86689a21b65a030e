#include "rovsmc/presets.hpp"

namespace rovsmc {

namespace {
Vec4 all(double v) {
  return Vec4::Constant(v);
}

ControllerParameters fixed_gain_preset(double alpha) {
  ControllerParameters c;
  c.observer.gamma1 = all(8.0);
  c.observer.gamma2 = GainLaw::fixed(all(3.0));
  c.observer.filter_time_constant = 0.005;
  c.law.alpha = all(alpha);
  c.law.beta = all(1.0);
  c.law.k1 = all(0.0);
  c.law.k2 = all(0.0);
  c.law.phi = all(3.0 / 7.0);  // unused with k2 = 0
  c.law.gain = GainLaw::fixed(all(3.0));
  c.law.boundary_layer = all(0.0);
  return c;
}
}  // namespace

ControllerParameters antsmc_preset() {
  ControllerParameters c;
  c.observer.gamma1 = all(8.0);
  c.observer.gamma2 = GainLaw::adapted(all(9.0), all(0.05), all(0.0));
  c.observer.filter_time_constant = 0.005;
  c.law.alpha = all(9.0 / 7.0);
  c.law.beta = all(1.0);
  c.law.k1 = all(1.0);
  c.law.k2 = all(1.0);
  c.law.phi = all(3.0 / 7.0);
  c.law.gain = GainLaw::adapted(all(9.0), all(0.05), all(0.0));
  c.law.boundary_layer = all(0.0);
  return c;
}

ControllerParameters ntsmc_preset() {
  return fixed_gain_preset(9.0 / 7.0);
}

ControllerParameters smc_preset() {
  return fixed_gain_preset(1.0);
}

ControllerParameters open_loop_preset() {
  ControllerParameters c = ntsmc_preset();
  c.open_loop.enabled = true;
  return c;
}

ControllerParameters pid_preset() {
  ControllerParameters c = ntsmc_preset();
  c.estimator = EstimatorType::kalman;
  c.law_type = LawType::pid;
  return c;
}

ControllerParameters preset(PresetId id) {
  switch (id) {
    case PresetId::antsmc:
      return antsmc_preset();
    case PresetId::ntsmc:
      return ntsmc_preset();
    case PresetId::smc:
      return smc_preset();
    case PresetId::pid:
      return pid_preset();
    case PresetId::open_loop:
      break;
  }
  return open_loop_preset();
}

std::optional<ControllerParameters> preset(std::string_view name) {
  const std::optional<PresetId> id = value_named(kPresetNames, name);
  if (!id) return std::nullopt;
  return preset(*id);
}

}  // namespace rovsmc
