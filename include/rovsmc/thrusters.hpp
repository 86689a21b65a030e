// The thruster chain, eq. (7) and Section IV: allocation tau -> f_cmd = clamp(B+ tau), and a
// first-order lag from the commanded to the actual thrust of each propeller.
//
// A layout is a list of 1..kMaxThrusters thrusters, each a point and a direction in the body
// frame (x forward, y starboard, z down; Fossen, SNAME). Column i of B is the force and yaw
// moment a unit command of thruster i gives: (d_x, d_y, d_z, (r x d)_z) = (d_x, d_y, d_z,
// r_x d_y - r_y d_x), for the 4 DOF (X, Y, Z, N). The paper's POLARIS is the shortcut of eq. (7):
// four horizontal thrusters at the angle a to the surge axis with the yaw arm L, and one vertical.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "rovsmc/allocation.hpp"
#include "rovsmc/compiled_configuration.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

/// One thruster of a layout. Its defaults are the paper's limits and lag (Table I, Section IV).
struct ThrusterSpec {
  std::string name;                      ///< unique in the layout, [A-Za-z0-9_-]+
  Vec3 position = Vec3::Zero();          ///< r, a point on the line of thrust, body frame [m]
  Vec3 direction = Vec3(1.0, 0.0, 0.0);  ///< d, thrust of a positive command (unit length)
  double max_forward = 1.6;              ///< largest forward thrust (> 0) [N]
  double max_backward = -3.2;            ///< largest backward thrust (< 0) [N]
  double time_constant = 0.2;            ///< T_thr, propeller lag [s]
};

/// The thrusters: a `layout` list, or (when it is empty) the paper's five of eq. (7) from
/// angle_deg and lever_arm. max_forward, max_backward and time_constant are the paper's
/// limits and lag, and the values a layout's thrusters take unless they give their own.
struct ThrusterParameters {
  double angle_deg = 30.0;     ///< a: horizontal thrusters' angle to the surge axis [deg]
  double lever_arm = 0.1;      ///< L: yaw moment arm of the horizontal thrusters [m]
  double max_forward = 1.6;    ///< tau_fmax: largest forward thrust [N]
  double max_backward = -3.2;  ///< tau_bmax: largest backward thrust (negative) [N]
  double time_constant = 0.2;  ///< T_thr: propeller lag [s]
  bool saturate = true;        ///< clamp commands to [max_backward, max_forward]
  /// 1..kMaxThrusters thrusters; empty: the paper's shortcut above.
  std::vector<ThrusterSpec> layout;
  /// How tau becomes commands (allocation.hpp): clamp(B+ tau) by default, or bounded WLS.
  AllocationParameters allocation;
};

/// The layout in use: `layout` with each direction made unit length, or the paper's five as a
/// list (named u1..u5; each horizontal thruster placed on its line of thrust at the distance L
/// from the origin, the vertical one at the origin: the paper gives a and L, not positions).
std::vector<ThrusterSpec> resolved_layout(const ThrusterParameters& parameters);

/// What is wrong with a layout, for the reader's message: `key` is the field ("layout",
/// "layout[2].direction", "layout[1].name"), `index` the thruster (-1: the whole layout).
struct LayoutProblem {
  int index = -1;
  std::string key;
  std::string problem;
  std::string allowed;
  bool rank_deficient = false;  ///< B lacks rank 4 (every thruster is valid by itself)
};

/// The first problem of `parameters`'s layout, or nothing: no thrusters, more than
/// kMaxThrusters, a duplicate or malformed name, a zero or non-finite direction, a non-finite
/// position, max_forward <= 0, max_backward >= 0, time_constant <= 0, a B without rank 4
/// (naming the DOF that cannot be actuated), or allocation.thrust_weights of another length. The
/// paper's shortcut (empty layout) is checked by the scalar keys' ranges instead.
std::optional<LayoutProblem> layout_problem(const ThrusterParameters& parameters);

/// Immutable thruster configuration: B (4 x N), its Moore-Penrose inverse, limits and lag.
/// Every per-thruster vector is a ThrustVector: entries past count() are zero on the way in
/// and out.
class Thrusters {
 public:
  /// `parameters` must pass layout_problem() (the scenario reader checks it).
  explicit Thrusters(const ThrusterParameters& parameters = {});

  const ThrusterParameters& parameters() const { return parameters_; }
  /// N, the number of thrusters.
  int count() const { return count_; }
  /// The layout in use, resolved_layout(parameters()) (built on each call: not for the loop).
  std::vector<ThrusterSpec> layout() const { return resolved_layout(parameters_); }

  /// B, eq. (7): body force/moment (X, Y, Z, N) = B f. Columns past count() are zero.
  const AllocationMatrix& allocation_matrix() const { return b_; }
  /// B+ = B^T (B B^T)^-1 (B has full row rank). Rows past count() are zero.
  const AllocationInverse& allocation_pseudoinverse() const { return b_pinv_; }
  /// Each thruster's [max_backward, max_forward]; -inf and +inf without saturation and past
  /// count().
  const ThrustVector& lower_limits() const { return lower_; }
  const ThrustVector& upper_limits() const { return upper_; }

  /// Each command clamped to [max_backward, max_forward] when saturation is on.
  ThrustVector clamp(const ThrustVector& f) const { return f.cwiseMax(lower_).cwiseMin(upper_); }
  /// The allocation of parameters().allocation: f_cmd = clamp(B+ tau) (pseudoinverse, the
  /// paper's) or the bounded WLS solution (allocation.hpp).
  const Allocator& allocator() const { return allocator_; }
  /// f_cmd of allocator(), cold-started.
  ThrustVector allocate(const Vec4& tau) const { return allocator_.allocate(tau).command; }
  /// True when a command sits at one of its limits (always false without saturation).
  bool at_limit(const ThrustVector& f_cmd) const {
    if (count_ <= kNarrow) {  // the entries past count() are 0 within (-inf, +inf)
      return ((f_cmd.head<kNarrow>().array() >= upper_.head<kNarrow>().array()) ||
              (f_cmd.head<kNarrow>().array() <= lower_.head<kNarrow>().array()))
          .any();
    }
    return ((f_cmd.array() >= upper_.array()) || (f_cmd.array() <= lower_.array())).any();
  }

  /// Body force of the thrusters, tau = B f, over the leading columns of count()'s bucket
  /// (compiled_configuration.hpp: thruster_bucket; the columns past count() are zero), a
  /// fixed-size product: for the paper's five, the operations of a fixed 4 x 5 B. `f` is a
  /// ThrustVector or the state's thrust block (no copy). `Bucket` > 0 states the bucket at
  /// compile time; 0 reads it.
  template <int Bucket = 0, class F>
  [[gnu::always_inline]] Vec4 body_force(const Eigen::MatrixBase<F>& f) const {
    if constexpr (Bucket > 0) {
      return b_.leftCols<Bucket>() * f.template head<Bucket>();
    } else {
      switch (bucket_) {  // kThrusterBuckets
        case 4:
          return body_force<4>(f);
        case 5:  // the paper's vehicle
          return body_force<5>(f);
        case 6:
          return body_force<6>(f);
        case 8:  // the BlueROV2 Heavy
          return body_force<8>(f);
        default:
          return body_force<12>(f);
      }
    }
  }
  /// thruster_bucket(count()).
  int bucket() const { return bucket_; }
  /// f_dot = (f_cmd - f) / T_thr, each thruster with its own T_thr.
  ThrustVector lag_derivative(const ThrustVector& f, const ThrustVector& f_cmd) const {
    ThrustVector rate;
    lag_derivative(f, f_cmd, rate);
    return rate;
  }
  /// The same into `rate` (a ThrustVector or the state's thrust block); `f` likewise. Up to 8
  /// thrusters, on the leading 8 entries only (the rest zero). `Bucket` as for body_force.
  template <int Bucket = 0, class F, class Rate>
  [[gnu::always_inline]] void lag_derivative(const Eigen::MatrixBase<F>& f,
                                             const ThrustVector& f_cmd, Rate&& rate) const {
    if (Bucket > kNarrow || (Bucket == 0 && count_ > kNarrow)) {
      rate = (f_cmd - f).cwiseProduct(inverse_time_constant_);
      return;
    }
    rate.template head<kNarrow>() = (f_cmd.head<kNarrow>() - f.template head<kNarrow>())
                                        .cwiseProduct(inverse_time_constant_.head<kNarrow>());
    rate.template tail<kMaxThrusters - kNarrow>().setZero();
  }

 private:
  // Up to this many thrusters (the paper's five, the BlueROV2 Heavy's eight) the per-thruster
  // operations run on the leading entries only: two packets of four instead of three.
  static constexpr int kNarrow = 8;
  ThrusterParameters parameters_;  // a copy allocates only for an explicit layout
  int count_;
  int bucket_;  // thruster_bucket(count_)
  AllocationMatrix b_;
  AllocationInverse b_pinv_;
  ThrustVector lower_;
  ThrustVector upper_;
  ThrustVector inverse_time_constant_;  // 1 / T_thr; zero past count()
  Allocator allocator_;                 // built from the above, last
};

/// The body force or moment one DOF can reach alone within the thrust limits: the minimum and
/// maximum of tau_j subject to B f = tau_j e_j (the other three DOF exactly zero) and
/// lower_limits() <= f <= upper_limits(), with the thrusts that reach them. Without saturation
/// the range is unbounded: min = -inf, max = +inf (any tau_j e_j is B (B+ tau_j e_j)), and the
/// thrusts are zero.
struct DofRange {
  double min = 0.0;                                ///< [N] (surge, sway, heave) or [N m] (yaw)
  double max = 0.0;                                ///< [N] or [N m]
  ThrustVector min_thrust = ThrustVector::Zero();  ///< an f reaching min [N]
  ThrustVector max_thrust = ThrustVector::Zero();  ///< an f reaching max [N]
  bool bounded() const { return std::isfinite(min) && std::isfinite(max); }
};

/// dof_range of DOF `dof` (0 surge X, 1 sway Y, 2 heave Z, 3 yaw N). A linear program, solved
/// exactly by enumerating its vertices (thrusters.cpp); at most C(12, 3) 2^9 = 112640 3 x 3
/// solves, a few milliseconds: for a report, not for the loop.
DofRange dof_range(const Thrusters& thrusters, int dof);

/// B of eq. (7) from the angle a [rad] and the lever arm L [m]: the paper's five columns.
Eigen::Matrix<double, kDof, 5> allocation_matrix(double angle_rad, double lever_arm);

/// B of a layout: column i is (d_x, d_y, d_z, r_x d_y - r_y d_x) of thruster i, with d as
/// given (resolved_layout() makes it unit length). Columns past the layout's size are zero.
AllocationMatrix allocation_matrix(const std::vector<ThrusterSpec>& layout);

/// What a 4 x N allocation matrix can actuate: its rank and singular values, and for a rank
/// below 4 the body force/moment directions (X, Y, Z, N) that no thrust reaches.
struct AllocationRank {
  int rank = 0;
  Vec4 singular_values = Vec4::Zero();  ///< descending; zero past N
  /// Unit vectors spanning the directions B f cannot produce (B's left null space): a DOF
  /// whose row of B is zero as that axis, the rest as a combination of dependent rows.
  std::vector<Vec4> unactuated;
  /// Empty for rank 4, else "heave (Z) cannot be actuated (its row of B is zero: ...)" and/or
  /// "sway (Y) and yaw (N) cannot be actuated independently (their rows of B are ...)".
  std::string problem;
};

/// The rank of the first `count` columns of `b` (singular values above 1e-9 x the largest).
AllocationRank allocation_rank(const AllocationMatrix& b, int count);

}  // namespace rovsmc
