// Fixed-size vector and matrix types, and the element-wise nonlinearities of the paper.
//
// Every 4-vector is ordered as the paper's 4-DOF model: earth-fixed (x, y, z, psi) for
// positions, body-fixed (u, v, w, r) for velocities and forces (X, Y, Z, N).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace rovsmc {

inline constexpr int kDof = 4;        ///< degrees of freedom: surge, sway, heave, yaw
inline constexpr int kThrusters = 5;  ///< four horizontal thrusters and one vertical

using Vec4 = Eigen::Matrix<double, kDof, 1>;
using Vec5 = Eigen::Matrix<double, kThrusters, 1>;
using Mat4 = Eigen::Matrix<double, kDof, kDof>;
using Mat45 = Eigen::Matrix<double, kDof, kThrusters>;
using Mat54 = Eigen::Matrix<double, kThrusters, kDof>;

/// sgn(x) with sgn(0) = 0 (the paper's convention).
inline double sgn(double x) {
  return static_cast<double>((x > 0.0) - (x < 0.0));
}

/// sig(x)^a = |x|^a sgn(x). sig(0)^a = 0 for every a; a = 1 returns x exactly.
inline double sig(double x, double a) {
  if (a == 1.0) return x;
  return x == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(x), a), x);
}

/// sat(x) = x clamped to [-1, 1] (eq. 65's boundary-layer switching is sat(s / Delta)).
inline double sat(double x) {
  return std::clamp(x, -1.0, 1.0);
}

inline Vec4 sgn(const Vec4& x) {
  return x.unaryExpr([](double v) { return sgn(v); });
}

/// Element-wise sig(x_i)^{a_i}.
inline Vec4 sig(const Vec4& x, const Vec4& a) {
  Vec4 out;
  for (int i = 0; i < kDof; ++i) out[i] = sig(x[i], a[i]);
  return out;
}

}  // namespace rovsmc
