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

void Observer::derivative(const ObserverState& x, const Vec4& eta_measured, double c, double s,
                          const Vec4& tau_obs, ObserverState& rate) const {
  // Position injection gamma1 sgn(eta - eta_hat), earth-fixed.
  const Vec4 injection = parameters_.gamma1.cwiseProduct(sgn(Vec4(eta_measured - x.eta_hat)));
  rate.eta_hat = rotate(c, s, x.nu_hat) + injection;
  // First-order filter: z tracks the low-frequency part of the injection.
  rate.z = (injection - x.z) * inverse_filter_time_constant_;
  // Velocity injection gamma2 sgn(z), rotated into the body frame (J^-1 = J^T).
  const Vec4 velocity_injection = rotate_transposed(c, s, x.gamma2.cwiseProduct(sgn(x.z)));
  rate.nu_hat = model_.acceleration(x.nu_hat, velocity_injection + tau_obs);
  rate.gamma2 = parameters_.gamma2.derivative(x.gamma2, x.z);
}

}  // namespace rovsmc
