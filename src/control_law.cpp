#include "rovsmc/control_law.hpp"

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
  // The presets of Table II (and any law with their exponents) run a body compiled for them.
  if (uniform_alpha_sevenths_ == 9 && !power_gain_zero_ && uniform_phi_sevenths_ == 3) {
    form_ = LawForm::antsmc;
  } else if (uniform_alpha_sevenths_ == 9 && power_gain_zero_) {
    form_ = LawForm::ntsmc;
  } else if (linear_surface_ && power_gain_zero_) {
    form_ = LawForm::smc;
  }
}

}  // namespace rovsmc
