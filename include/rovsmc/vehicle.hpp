// The 4-DOF ROV model, eqs. (1)-(6) and Table I of the paper.
//
//   eta_dot = J(psi) nu                                   (earth-fixed NED, z down)
//   M nu_dot + C(nu) nu + D(nu) nu + g = tau + J^T(psi) d  (body-fixed)
//
// The same functions evaluate the true plant (Table I) and the nominal model used by the
// observer and the controller (Table I scaled, see `scaled`).
#pragma once

#include "rovsmc/heading.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

/// Hydrodynamic derivatives in Fossen's notation (SNAME), one per DOF (u, v, w, r).
struct Derivatives4 {
  double surge = 0.0;  ///< X_*
  double sway = 0.0;   ///< Y_*
  double heave = 0.0;  ///< Z_*
  double yaw = 0.0;    ///< N_*
  Vec4 vec() const { return Vec4(surge, sway, heave, yaw); }
};

/// Physical parameters of the vehicle; the defaults are Table I (POLARIS ROV).
struct VehicleParameters {
  double mass = 5.1;       ///< m [kg]
  double weight = 50.0;    ///< W [N]
  double buoyancy = 50.4;  ///< W_B [N]
  double inertia_z = 0.9;  ///< I_z [kg m^2]
  /// X_udot, Y_vdot, Z_wdot [kg]; N_rdot [kg m^2]. Negative for a real vehicle.
  Derivatives4 added_mass{-3.3, -4.3, -6.4, -1.8};
  /// X_u, Y_v, Z_w [kg/s]; N_r [kg m^2/(s rad)]. Negative for a real vehicle.
  Derivatives4 linear_damping{-11.2, -13.5, -16.5, -9.6};
  /// X_u|u|, Y_v|v|, Z_w|w| [kg/m]; N_r|r| [kg m^2/rad^2]. Negative for a real vehicle.
  Derivatives4 quadratic_damping{-3.2, -2.7, -3.5, -1.3};
};

/// Every parameter multiplied by `factor` (Section IV: the nominal model is 0.8 x Table I).
VehicleParameters scaled(const VehicleParameters& p, double factor);

/// Constant quantities derived once from the parameters; the state-dependent matrices are
/// evaluated by the functions below. Immutable after construction.
class VehicleModel {
 public:
  explicit VehicleModel(const VehicleParameters& parameters = {});

  const VehicleParameters& parameters() const { return parameters_; }

  /// Diagonal of M = diag(m - X_udot, m - Y_vdot, m - Z_wdot, I_z - N_rdot), eq. (3).
  const Vec4& inertia() const { return inertia_; }
  Mat4 inertia_matrix() const { return inertia_.asDiagonal(); }

  /// C(nu), eq. (4), skew-symmetric. **Erratum**: entry (2,4) is +M2 u, not the printed -M2 u.
  Mat4 coriolis(const Vec4& nu) const;
  /// C(nu) nu = (-M1 v r, M2 u r, 0, M1 v u - M2 u v) without forming the matrix, with
  /// M1 = m - Y_vdot, M2 = m - X_udot. On the four lanes: ((-M1, M2, 0, M1) (v, u, 0, v))
  /// (r, r, 0, u) minus ((0, 0, 0, M2) (0, 0, 0, u)) (0, 0, 0, v), the scalar formula's
  /// products in its order in each lane (x - (+0) is x, and 0 0 0 - 0 0 0 is +0).
  [[gnu::always_inline]] Vec4 coriolis_times(const Vec4& nu) const {
    using packet::Real4;
    const Real4 p = packet::load(nu);
    const Real4 zero = packet::broadcast(0.0);
    const Real4 first =
        (packet::load(coriolis_first_) * __builtin_shufflevector(p, zero, 1, 0, 4, 1)) *
        __builtin_shufflevector(p, zero, 3, 3, 4, 0);
    const Real4 second =
        (packet::load(coriolis_second_) * __builtin_shufflevector(p, zero, 4, 4, 4, 0)) *
        __builtin_shufflevector(p, zero, 4, 4, 4, 1);
    return packet::to_vec4(first - second);
  }

  /// Diagonal of D(nu) = -diag(X_u + X_u|u| |u|, ...), eq. (5). **Erratum**: |u| and the minus
  /// sign, so that D > 0 with Table I's negative derivatives (Property 1).
  [[gnu::always_inline]] Vec4 damping(const Vec4& nu) const {
    return -(linear_damping_ + quadratic_damping_.cwiseProduct(nu.cwiseAbs()));
  }
  Mat4 damping_matrix(const Vec4& nu) const { return damping(nu).asDiagonal(); }

  /// g = [0, 0, W_B - W, 0]^T, eq. (6): positive buoyancy pushes the vehicle up (z decreasing).
  const Vec4& restoring() const { return restoring_; }

  /// C(nu) nu + D(nu) nu + g: every term of the body-frame equation except inertia and input.
  [[gnu::always_inline]] Vec4 bias_forces(const Vec4& nu) const {
    return coriolis_times(nu) + damping(nu).cwiseProduct(nu) + restoring_;
  }

  /// nu_dot = M^-1 (tau_body - C(nu) nu - D(nu) nu - g), with tau_body every applied force.
  [[gnu::always_inline]] Vec4 acceleration(const Vec4& nu, const Vec4& tau_body) const {
    return acceleration_from_bias(bias_forces(nu), tau_body);
  }
  /// The same with bias = bias_forces(nu) already at hand.
  [[gnu::always_inline]] Vec4 acceleration_from_bias(const Vec4& bias, const Vec4& tau_body) const {
    return inertia_inverse_.cwiseProduct(tau_body - bias);
  }

  /// With an ocean current (current.hpp; Fossen 2021, Section 10.3, eqs. (10.131)-(10.134)):
  ///   M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g = tau_body
  /// with nu_r = nu - nu_c and M_A nu_r_dot = M_A nu_dot - M_A nu_c_dot, so
  ///   nu_dot = M^-1 (tau_body - C_RB(nu) nu - C_A(nu_r) nu_r - D(nu_r) nu_r - g + M_A nu_c_dot).
  /// C(nu) of eq. (4) splits into its rigid-body part (m) and its added-mass part (-X_udot,
  /// -Y_vdot): C_RB(nu) nu = m (-v r, u r, 0, 0) (its yaw entry m v u - m u v is zero, written
  /// as zero), C_A(nu_r) nu_r = (Y_vdot v_r r, -X_udot u_r r, 0, (X_udot - Y_vdot) u_r v_r)
  /// (the yaw current is zero, so r_r = r; the last entry is the Munk moment). Their sum at
  /// nu_r = nu is C(nu) nu. M_A = -diag(X_udot, Y_vdot, Z_wdot, N_rdot).
  Vec4 acceleration_in_current(const Vec4& nu, const Vec4& nu_r, const Vec4& nu_c_dot,
                               const Vec4& tau_body) const;

  // The state-dependent terms above are inline, always: they are evaluated several times in
  // every right-hand side, a call between functions of the library is not inlined without LTO,
  // and a translation unit of many compiled bodies (simulation_loop.hpp) exhausts GCC's
  // inlining budget.

 private:
  VehicleParameters parameters_;
  Vec4 inertia_;
  Vec4 inertia_inverse_;
  Vec4 restoring_;
  Vec4 linear_damping_;     // X_u, Y_v, Z_w, N_r
  Vec4 quadratic_damping_;  // X_u|u|, Y_v|v|, Z_w|w|, N_r|r|
  double m1_;               // M1 = m - Y_vdot
  double m2_;               // M2 = m - X_udot
  Vec4 coriolis_first_;     // (-M1, M2, 0, M1), see coriolis_times
  Vec4 coriolis_second_;    // (0, 0, 0, M2)
};

/// J(psi), eq. (2): body-fixed velocity to earth-fixed rate. Orthogonal, so J^-1 = J^T. Its
/// cosine and sine are heading_cos_sin(psi), as in every J of the loop.
Mat4 rotation(double psi);
/// dJ/dpsi, so that J_dot = r dJ/dpsi.
Mat4 rotation_derivative(double psi);

/// J(psi) v = (c v0 - s v1, s v0 + c v1, v2, v3) and J(psi)^T v = (c v0 + s v1, -s v0 + c v1,
/// v2, v3), with the sine and cosine of psi given (no trigonometry). On the four lanes at once:
/// (c v0, s v0, 1 v2, 1 v3) minus, plus, minus, plus (s v1, c v1, +0, -0) for J, and
/// (c v0, -s v0, 1 v2, 1 v3) plus (s v1, c v1, -0, -0) for J^T. Each lane is the same two
/// products and one sum as the scalar formula; 1 v and v -/+ the signed zero are v exactly.
inline Vec4 rotate(double c, double s, const Vec4& v) {
  using packet::Real4;
  const Real4 p = packet::load(v);
  const Real4 first = Real4{c, s, 1.0, 1.0} * __builtin_shufflevector(p, p, 0, 0, 2, 3);
  const Real4 second =
      Real4{s, c, 0.0, -0.0} * __builtin_shufflevector(p, packet::broadcast(0.0), 1, 1, 4, 4);
  return packet::to_vec4(packet::subtract_add(first, second));
}
inline Vec4 rotate_transposed(double c, double s, const Vec4& v) {
  using packet::Real4;
  const Real4 p = packet::load(v);
  const Real4 first = Real4{c, -s, 1.0, 1.0} * __builtin_shufflevector(p, p, 0, 0, 2, 3);
  const Real4 second =
      Real4{s, c, -0.0, -0.0} * __builtin_shufflevector(p, packet::broadcast(0.0), 1, 1, 4, 4);
  return packet::to_vec4(first + second);
}

}  // namespace rovsmc
