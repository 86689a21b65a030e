#include "rovsmc/control_law.hpp"

namespace rovsmc {

namespace {

// k2 sig(s)^phi, the power reaching term of eq. (41). With k2 = 0 (NTSMC, eq. 63; SMC, eq. 64)
// it is a signed zero, bit for bit 0 sig(s)^phi, and the power is not evaluated. `phi_sevenths`
// > 0 selects the seventh-root path for phi = n/7 (the paper's 3/7), else std::pow.
double power_reaching_term(double k2, double s, double phi, int phi_sevenths) {
  if (k2 == 0.0 && std::isfinite(s)) return k2 * (s < 0.0 ? -0.0 : 0.0);
  if (phi_sevenths > 0) return k2 * sig_sevenths(s, seventh_root(std::abs(s)), phi_sevenths);
  return k2 * sig(s, phi);
}

}  // namespace

ControlLaw::ControlLaw(const VehicleModel& nominal_model, const ControlLawParameters& p)
    : model_(nominal_model),
      parameters_(p),
      beta_alpha_inverse_(p.beta.cwiseProduct(p.alpha).cwiseInverse()),
      two_minus_alpha_(Vec4::Constant(2.0) - p.alpha) {
  for (int i = 0; i < kDof; ++i) {
    boundary_layer_inverse_[i] = p.boundary_layer[i] > 0.0 ? 1.0 / p.boundary_layer[i] : 0.0;
    // alpha = n/7 in (1, 2), so 2 - alpha = (14 - n)/7 shares the seventh root of |e2|.
    const int n = p.alpha[i] == 1.0 ? 0 : exponent_in_sevenths(p.alpha[i]);
    alpha_sevenths_[i] = n > 7 && n < 14 ? n : 0;
    phi_sevenths_[i] = exponent_in_sevenths(p.phi[i]);
  }
}

void ControlLaw::evaluate(const Vec4& eta_hat, const Vec4& nu_hat, double c, double s,
                          const SignalSample& reference, const Vec4& switching_gain,
                          ControlOutput& out) const {
  const ControlLawParameters& p = parameters_;
  // Estimated tracking errors, earth-fixed (eq. 37).
  const Vec4 e1 = eta_hat - reference.value;
  const Vec4 e2 = rotate(c, s, nu_hat) - reference.rate;
  // Per DOF: s = e1 + beta sig(e2)^alpha (eq. 39) and the reaching term
  // (k1 s + k2 sig(s)^phi + sig(e2)^(2-alpha)) / (beta alpha) + K switch(s). For alpha = n/7,
  // sig(e2)^alpha and sig(e2)^(2-alpha) come from one seventh root of |e2|. (Called once per
  // DOF with a constant index, so that the results stay in registers.)
  struct Terms {
    double surface;
    double reaching;
  };
  const auto terms = [&](int i) {
    double e2_alpha;
    double e2_two_minus_alpha;
    if (const int n = alpha_sevenths_[i]; n > 0) {
      const double root = seventh_root(std::abs(e2[i]));
      e2_alpha = sig_sevenths(e2[i], root, n);
      e2_two_minus_alpha = sig_sevenths(e2[i], root, 14 - n);
    } else {
      e2_alpha = sig(e2[i], p.alpha[i]);
      e2_two_minus_alpha = sig(e2[i], two_minus_alpha_[i]);
    }
    const double si = e1[i] + p.beta[i] * e2_alpha;
    const double switching =
        p.boundary_layer[i] > 0.0 ? sat(si * boundary_layer_inverse_[i]) : sgn(si);
    return Terms{si, (p.k1[i] * si + power_reaching_term(p.k2[i], si, p.phi[i], phi_sevenths_[i]) +
                      e2_two_minus_alpha) *
                             beta_alpha_inverse_[i] +
                         switching_gain[i] * switching};
  };
  const Terms x = terms(0);
  const Terms y = terms(1);
  const Terms z = terms(2);
  const Terms yaw = terms(3);
  // J_dot nu_hat = r_hat dJ/dpsi nu_hat (the yaw rate is not measured: r_hat = nu_hat[3]).
  const double r_hat = nu_hat[3];
  const Vec4 jdot_nu = make_vec4(r_hat * (-s * nu_hat[0] - c * nu_hat[1]),
                                 r_hat * (c * nu_hat[0] - s * nu_hat[1]), 0.0, 0.0);
  // tau1 + tau2 + tau3 = M0 J^T (eta_d_ddot - J_dot nu_hat - reaching) + C0 nu + D0 nu + g0.
  const Vec4 desired_acceleration = reference.acceleration - jdot_nu -
                                    make_vec4(x.reaching, y.reaching, z.reaching, yaw.reaching);
  out.tau = model_.inertia().cwiseProduct(rotate_transposed(c, s, desired_acceleration)) +
            model_.bias_forces(nu_hat);
  out.sliding_variable = make_vec4(x.surface, y.surface, z.surface, yaw.surface);
}

}  // namespace rovsmc
