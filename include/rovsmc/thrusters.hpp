// The thruster chain, eq. (7) and Section IV: allocation tau -> f_cmd = clamp(B+ tau), and a
// first-order lag from the commanded to the actual thrust of each propeller.
#pragma once

#include "rovsmc/types.hpp"

namespace rovsmc {

/// Thruster layout and limits; defaults are the paper's (a = 30 deg, L = 0.1 m, Table I).
struct ThrusterParameters {
  double angle_deg = 30.0;     ///< a: horizontal thrusters' angle to the surge axis [deg]
  double lever_arm = 0.1;      ///< L: yaw moment arm of the horizontal thrusters [m]
  double max_forward = 1.6;    ///< tau_fmax: largest forward thrust [N]
  double max_backward = -3.2;  ///< tau_bmax: largest backward thrust (negative) [N]
  double time_constant = 0.2;  ///< T_thr: propeller lag [s]
  bool saturate = true;        ///< clamp commands to [max_backward, max_forward]
};

/// Immutable thruster configuration: B (4x5), its Moore-Penrose inverse, limits and lag.
class Thrusters {
 public:
  explicit Thrusters(const ThrusterParameters& parameters = {});

  const ThrusterParameters& parameters() const { return parameters_; }

  /// B, eq. (7): body force/moment (X, Y, Z, N) = B f.
  const Mat45& allocation_matrix() const { return b_; }
  /// B+ = B^T (B B^T)^-1 (B has full row rank).
  const Mat54& allocation_pseudoinverse() const { return b_pinv_; }

  /// Each command clamped to [max_backward, max_forward] when saturation is on.
  Vec5 clamp(const Vec5& f) const {
    if (!parameters_.saturate) return f;
    return f.cwiseMax(parameters_.max_backward).cwiseMin(parameters_.max_forward);
  }
  /// f_cmd = clamp(B+ tau).
  Vec5 allocate(const Vec4& tau) const { return clamp(b_pinv_ * tau); }
  /// True when command i sits at one of its limits (always false without saturation).
  bool at_limit(const Vec5& f_cmd) const;

  /// Body force of the thrusters, tau = B f.
  Vec4 body_force(const Vec5& f) const { return b_ * f; }
  /// f_dot = (f_cmd - f) / T_thr.
  Vec5 lag_derivative(const Vec5& f, const Vec5& f_cmd) const {
    return (f_cmd - f) * inverse_time_constant_;
  }

 private:
  ThrusterParameters parameters_;
  Mat45 b_;
  Mat54 b_pinv_;
  double inverse_time_constant_;
};

/// B of eq. (7) from the angle a [rad] and the lever arm L [m].
Mat45 allocation_matrix(double angle_rad, double lever_arm);

}  // namespace rovsmc
