#include "rovsmc/vehicle.hpp"

namespace rovsmc {

namespace {
Derivatives4 scaled(const Derivatives4& d, double f) {
  return {d.surge * f, d.sway * f, d.heave * f, d.yaw * f};
}

// The bodies of the state-dependent terms, shared by the member functions below. They are
// internal so that bias_forces() and acceleration() inline them: a call between exported
// functions is not inlined in a shared-library build (-fPIC, semantic interposition), and the
// model is evaluated several times in every right-hand side.

// C(nu) nu, eq. (4), with M1 = m - Y_vdot, M2 = m - X_udot.
inline Vec4 coriolis_product(double m1, double m2, const Vec4& nu) {
  const double u = nu[0];
  const double v = nu[1];
  const double r = nu[3];
  return make_vec4(-m1 * v * r, m2 * u * r, 0.0, m1 * v * u - m2 * u * v);
}

// Diagonal of D(nu), eq. (5) with the erratum (|u| and the leading minus).
inline Vec4 damping_diagonal(const VehicleParameters& p, const Vec4& nu) {
  const Vec4 linear = p.linear_damping.vec();
  const Vec4 quadratic = p.quadratic_damping.vec();
  return -(linear + quadratic.cwiseProduct(nu.cwiseAbs()));
}

// C(nu) nu + D(nu) nu + g.
inline Vec4 bias(const VehicleParameters& p, double m1, double m2, const Vec4& restoring,
                 const Vec4& nu) {
  return coriolis_product(m1, m2, nu) + damping_diagonal(p, nu).cwiseProduct(nu) + restoring;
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
      m1_(p.mass - p.added_mass.sway),
      m2_(p.mass - p.added_mass.surge) {}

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

Vec4 VehicleModel::coriolis_times(const Vec4& nu) const {
  return coriolis_product(m1_, m2_, nu);
}

Vec4 VehicleModel::damping(const Vec4& nu) const {
  return damping_diagonal(parameters_, nu);
}

Vec4 VehicleModel::bias_forces(const Vec4& nu) const {
  return bias(parameters_, m1_, m2_, restoring_, nu);
}

Vec4 VehicleModel::acceleration(const Vec4& nu, const Vec4& tau_body) const {
  return inertia_inverse_.cwiseProduct(tau_body - bias(parameters_, m1_, m2_, restoring_, nu));
}

Mat4 rotation(double psi) {
  const double c = std::cos(psi);
  const double s = std::sin(psi);
  Mat4 j = Mat4::Identity();
  j(0, 0) = c;
  j(0, 1) = -s;
  j(1, 0) = s;
  j(1, 1) = c;
  return j;
}

Mat4 rotation_derivative(double psi) {
  const double c = std::cos(psi);
  const double s = std::sin(psi);
  Mat4 dj = Mat4::Zero();
  dj(0, 0) = -s;
  dj(0, 1) = -c;
  dj(1, 0) = c;
  dj(1, 1) = -s;
  return dj;
}

Vec4 rotate(double c, double s, const Vec4& v) {
  return Vec4(c * v[0] - s * v[1], s * v[0] + c * v[1], v[2], v[3]);
}

Vec4 rotate_transposed(double c, double s, const Vec4& v) {
  return Vec4(c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2], v[3]);
}

}  // namespace rovsmc
