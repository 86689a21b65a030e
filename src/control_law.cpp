#include "rovsmc/control_law.hpp"

#include <limits>

#include "rovsmc/packet.hpp"

namespace rovsmc {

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
  const auto uniform = [](const Eigen::Matrix<int, kDof, 1>& v) {
    return (v.array() == v[0]).all() ? v[0] : 0;
  };
  uniform_alpha_sevenths_ = uniform(alpha_sevenths_);
  uniform_phi_sevenths_ = uniform(phi_sevenths_);
  linear_surface_ = (p.alpha.array() == 1.0).all();
  power_gain_zero_ = (p.k2.array() == 0.0).all();
  boundary_layer_ = (p.boundary_layer.array() > 0.0).any();
}

void ControlLaw::evaluate(const Vec4& eta_hat, const Vec4& nu_hat, double c, double s,
                          const SignalSample& reference, const Vec4& switching_gain,
                          ControlOutput& out) const {
  using packet::Real4;
  const ControlLawParameters& p = parameters_;
  // Estimated tracking errors, earth-fixed (eq. 37).
  const Real4 e1 = packet::load(eta_hat - reference.value);
  const Vec4 e2_vec = rotate(c, s, nu_hat) - reference.rate;
  const Real4 e2 = packet::load(e2_vec);
  // sig(e2)^alpha and sig(e2)^(2 - alpha), the four DOF at once. For alpha = n/7 on every DOF
  // (Table II: 9/7) both come from one seventh root of |e2|; alpha = 1 (SMC) is e2 itself;
  // any other exponents take std::pow per DOF.
  Real4 e2_alpha;
  Real4 e2_two_minus_alpha;
  if (const int n = uniform_alpha_sevenths_; n > 0) {
    const Real4 root = seventh_root(packet::abs(e2));
    e2_alpha = sig_sevenths(e2, root, n);
    e2_two_minus_alpha = sig_sevenths(e2, root, 14 - n);
  } else if (linear_surface_) {
    e2_alpha = e2;
    e2_two_minus_alpha = e2;
  } else {
    for (int i = 0; i < kDof; ++i) {
      if (const int m = alpha_sevenths_[i]; m > 0) {
        const double root = seventh_root(std::abs(e2[i]));
        e2_alpha[i] = sig_sevenths(e2[i], root, m);
        e2_two_minus_alpha[i] = sig_sevenths(e2[i], root, 14 - m);
      } else {
        e2_alpha[i] = sig(e2[i], p.alpha[i]);
        e2_two_minus_alpha[i] = sig(e2[i], two_minus_alpha_[i]);
      }
    }
  }
  // s = e1 + beta sig(e2)^alpha (eq. 39).
  const Real4 surface = e1 + packet::load(p.beta) * e2_alpha;
  // k2 sig(s)^phi, the power reaching term of eq. (41). With k2 = 0 on every DOF (NTSMC,
  // eq. 63; SMC, eq. 64) it is a signed zero, bit for bit 0 sig(s)^phi wherever s is finite,
  // and the power is not evaluated (a non-finite s gives 0 s = NaN, as 0 sig(s)^phi does).
  const Real4 k2 = packet::load(p.k2);
  Real4 power;
  if (power_gain_zero_) {
    const Real4 finite = packet::broadcast(std::numeric_limits<double>::max());
    const Real4 signed_zero = packet::select(surface < packet::broadcast(0.0),
                                             packet::broadcast(-0.0), packet::broadcast(0.0));
    power = k2 * packet::select(packet::abs(surface) <= finite, signed_zero, surface);
  } else if (const int n = uniform_phi_sevenths_; n > 0) {
    power = k2 * sig_sevenths(surface, seventh_root(packet::abs(surface)), n);
  } else {
    for (int i = 0; i < kDof; ++i) {
      const int m = phi_sevenths_[i];
      power[i] = p.k2[i] * (m > 0 ? sig_sevenths(surface[i], seventh_root(std::abs(surface[i])), m)
                                  : sig(surface[i], p.phi[i]));
    }
  }
  // The switching term: sgn(s), or sat(s / Delta) where a boundary layer is set (eq. 65).
  Real4 switching = packet::sgn(surface);
  if (boundary_layer_) {
    switching =
        packet::select(packet::load(p.boundary_layer) > packet::broadcast(0.0),
                       packet::sat(surface * packet::load(boundary_layer_inverse_)), switching);
  }
  // The reaching terms (k1 s + k2 sig(s)^phi + sig(e2)^(2-alpha)) / (beta alpha) + K switch(s).
  const Real4 reaching = (packet::load(p.k1) * surface + power + e2_two_minus_alpha) *
                             packet::load(beta_alpha_inverse_) +
                         packet::load(switching_gain) * switching;
  // J_dot nu_hat = r_hat dJ/dpsi nu_hat (the yaw rate is not measured: r_hat = nu_hat[3]).
  const double r_hat = nu_hat[3];
  const Vec4 jdot_nu = make_vec4(r_hat * (-s * nu_hat[0] - c * nu_hat[1]),
                                 r_hat * (c * nu_hat[0] - s * nu_hat[1]), 0.0, 0.0);
  // tau1 + tau2 + tau3 = M0 J^T (eta_d_ddot - J_dot nu_hat - reaching) + C0 nu + D0 nu + g0.
  const Vec4 desired_acceleration = reference.acceleration - jdot_nu - packet::to_vec4(reaching);
  out.tau = model_.inertia().cwiseProduct(rotate_transposed(c, s, desired_acceleration)) +
            model_.bias_forces(nu_hat);
  out.sliding_variable = packet::to_vec4(surface);
}

}  // namespace rovsmc
