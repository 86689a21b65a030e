#include "rovsmc/vehicle.hpp"

namespace rovsmc {

namespace {
Derivatives4 scaled(const Derivatives4& d, double f) {
  return {d.surge * f, d.sway * f, d.heave * f, d.yaw * f};
}
}  // namespace

VehicleParameters scaled(const VehicleParameters& p, double factor) {
  VehicleParameters out;
  out.mass = p.mass * factor;
  out.weight = p.weight * factor;
  out.buoyancy = p.buoyancy * factor;
  out.inertia_z = p.inertia_z * factor;
  out.added_mass = scaled(p.added_mass, factor);
  out.linear_damping = scaled(p.linear_damping, factor);
  out.quadratic_damping = scaled(p.quadratic_damping, factor);
  return out;
}

VehicleModel::VehicleModel(const VehicleParameters& p)
    : parameters_(p),
      inertia_(p.mass - p.added_mass.surge, p.mass - p.added_mass.sway, p.mass - p.added_mass.heave,
               p.inertia_z - p.added_mass.yaw),
      inertia_inverse_(inertia_.cwiseInverse()),
      restoring_(0.0, 0.0, p.buoyancy - p.weight, 0.0),
      linear_damping_(p.linear_damping.vec()),
      quadratic_damping_(p.quadratic_damping.vec()),
      m1_(p.mass - p.added_mass.sway),
      m2_(p.mass - p.added_mass.surge),
      coriolis_first_(-m1_, m2_, 0.0, m1_),
      coriolis_second_(0.0, 0.0, 0.0, m2_) {}

Vec4 VehicleModel::acceleration_in_current(const Vec4& nu, const Vec4& nu_r, const Vec4& nu_c_dot,
                                           const Vec4& tau_body) const {
  const VehicleParameters& p = parameters_;
  const double u = nu[0], v = nu[1], r = nu[3];
  const double u_r = nu_r[0], v_r = nu_r[1];
  const Vec4 rigid_body(-p.mass * v * r, p.mass * u * r, 0.0, 0.0);  // C_RB(nu) nu
  const Vec4 added_mass(p.added_mass.sway * v_r * r, -p.added_mass.surge * u_r * r, 0.0,
                        (p.added_mass.surge - p.added_mass.sway) * u_r * v_r);  // C_A(nu_r) nu_r
  const Vec4 added_mass_rate = -p.added_mass.vec().cwiseProduct(nu_c_dot);      // M_A nu_c_dot
  return inertia_inverse_.cwiseProduct(tau_body - rigid_body - added_mass -
                                       damping(nu_r).cwiseProduct(nu_r) - restoring_ +
                                       added_mass_rate);
}

Mat4 VehicleModel::coriolis(const Vec4& nu) const {
  const double u = nu[0];
  const double v = nu[1];
  Mat4 c = Mat4::Zero();
  c(0, 3) = -m1_ * v;
  c(1, 3) = m2_ * u;  // erratum: the paper prints -M2 u; skew-symmetry needs +M2 u
  c(3, 0) = m1_ * v;
  c(3, 1) = -m2_ * u;
  return c;
}

Mat4 rotation(double psi) {
  const CosSin cs = heading_cos_sin(psi);
  const double c = cs.cos;
  const double s = cs.sin;
  Mat4 j = Mat4::Identity();
  j(0, 0) = c;
  j(0, 1) = -s;
  j(1, 0) = s;
  j(1, 1) = c;
  return j;
}

Mat4 rotation_derivative(double psi) {
  const CosSin cs = heading_cos_sin(psi);
  const double c = cs.cos;
  const double s = cs.sin;
  Mat4 dj = Mat4::Zero();
  dj(0, 0) = -s;
  dj(0, 1) = -c;
  dj(1, 0) = c;
  dj(1, 1) = -s;
  return dj;
}

}  // namespace rovsmc
