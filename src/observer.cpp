#include "rovsmc/observer.hpp"

namespace rovsmc {

Observer::Observer(const VehicleModel& nominal_model, const ObserverParameters& parameters)
    : model_(nominal_model),
      parameters_(parameters),
      inverse_filter_time_constant_(1.0 / parameters.filter_time_constant) {}

ObserverState Observer::initial_state(const Vec4& eta_hat, const Vec4& nu_hat) const {
  ObserverState s;
  s.eta_hat = eta_hat;
  s.nu_hat = nu_hat;
  s.z = Vec4::Zero();
  s.gamma2 = parameters_.gamma2.initial;
  return s;
}

}  // namespace rovsmc
