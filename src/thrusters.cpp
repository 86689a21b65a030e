#include "rovsmc/thrusters.hpp"

#include <Eigen/LU>
#include <numbers>

namespace rovsmc {

Mat45 allocation_matrix(double a, double l) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Mat45 b;
  // clang-format off
  b <<  c,  c, -c, -c, 0.0,
       -s,  s,  s, -s, 0.0,
      0.0, 0.0, 0.0, 0.0, 1.0,
       -l,  l, -l,  l, 0.0;
  // clang-format on
  return b;
}

Thrusters::Thrusters(const ThrusterParameters& p)
    : parameters_(p),
      b_(rovsmc::allocation_matrix(p.angle_deg * std::numbers::pi / 180.0, p.lever_arm)),
      b_pinv_(b_.transpose() * (b_ * b_.transpose()).inverse()),
      inverse_time_constant_(1.0 / p.time_constant) {}

bool Thrusters::at_limit(const Vec5& f_cmd) const {
  if (!parameters_.saturate) return false;
  return (f_cmd.array() >= parameters_.max_forward).any() ||
         (f_cmd.array() <= parameters_.max_backward).any();
}

}  // namespace rovsmc
