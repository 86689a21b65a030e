#include "rovsmc/control_law.hpp"

namespace rovsmc {

ControlLaw::ControlLaw(const VehicleModel& nominal_model, const ControlLawParameters& p)
    : model_(nominal_model),
      parameters_(p),
      beta_alpha_inverse_(p.beta.cwiseProduct(p.alpha).cwiseInverse()),
      two_minus_alpha_(Vec4::Constant(2.0) - p.alpha) {
  for (int i = 0; i < kDof; ++i) {
    boundary_layer_inverse_[i] = p.boundary_layer[i] > 0.0 ? 1.0 / p.boundary_layer[i] : 0.0;
  }
}

void ControlLaw::evaluate(const Vec4& eta_hat, const Vec4& nu_hat, double c, double s,
                          const SignalSample& reference, const Vec4& switching_gain,
                          ControlOutput& out) const {
  const ControlLawParameters& p = parameters_;
  // Estimated tracking errors, earth-fixed (eq. 37).
  const Vec4 e1 = eta_hat - reference.value;
  const Vec4 e2 = rotate(c, s, nu_hat) - reference.rate;
  Vec4 surface;   // s = e1 + beta sig(e2)^alpha (eq. 39)
  Vec4 reaching;  // (k1 s + k2 sig(s)^phi + sig(e2)^(2-alpha)) / (beta alpha) + K switch(s)
  for (int i = 0; i < kDof; ++i) {
    surface[i] = e1[i] + p.beta[i] * sig(e2[i], p.alpha[i]);
  }
  for (int i = 0; i < kDof; ++i) {
    const double si = surface[i];
    const double switching =
        p.boundary_layer[i] > 0.0 ? sat(si * boundary_layer_inverse_[i]) : sgn(si);
    reaching[i] = (p.k1[i] * si + p.k2[i] * sig(si, p.phi[i]) + sig(e2[i], two_minus_alpha_[i])) *
                      beta_alpha_inverse_[i] +
                  switching_gain[i] * switching;
  }
  // J_dot nu_hat = r_hat dJ/dpsi nu_hat (the yaw rate is not measured: r_hat = nu_hat[3]).
  const double r_hat = nu_hat[3];
  const Vec4 jdot_nu(r_hat * (-s * nu_hat[0] - c * nu_hat[1]),
                     r_hat * (c * nu_hat[0] - s * nu_hat[1]), 0.0, 0.0);
  // tau1 + tau2 + tau3 = M0 J^T (eta_d_ddot - J_dot nu_hat - reaching) + C0 nu + D0 nu + g0.
  const Vec4 desired_acceleration = reference.acceleration - jdot_nu - reaching;
  out.tau = model_.inertia().cwiseProduct(rotate_transposed(c, s, desired_acceleration)) +
            model_.bias_forces(nu_hat);
  out.sliding_variable = surface;
}

}  // namespace rovsmc
