// Thrust allocation: from the body force/moment tau the controller asks for to the N thruster
// commands f_cmd (docs/allocation.md).
//
//   pseudoinverse (the paper, eq. 7):  f_cmd = clamp(B+ tau), each command clamped to its limits.
//   wls (bounded weighted least squares, Haerkegaard, IEEE CDC 2002; Johansen and Fossen,
//   Automatica 49 (2013), Section 3.3):
//
//       f_cmd = argmin  || W_tau (B f - tau) ||^2 + gamma || W_f f ||^2
//               subject to  f_min <= f <= f_max
//
//   with W_tau = diag(dof_weights) (which DOF wins when the demand cannot be met) and
//   W_f = diag(thrust_weights), gamma > 0 the small regularization that picks the least-effort
//   f among the exact ones. This is the form; Haerkegaard writes the same problem as
//   ||W_u (u - u_d)||^2 + gamma' ||W_v (B u - v)||^2 with u_d = 0 and gamma' = 1 / gamma.
//   As a least-squares problem: min || A f - d ||^2, A = [W_tau B; sqrt(gamma) W_f],
//   d = [W_tau tau; 0]. gamma > 0 and W_f > 0 make A of full column rank: the minimizer is
//   unique.
//
// The solver is Haerkegaard's primal active-set method for box constraints: a working set W of
// thrusters fixed at a limit; each iteration solves the equality-constrained problem of the free
// thrusters (a Householder QR of the 4 + |F| by |F| matrix [W_tau B_F; sqrt(gamma) W_f,F]), then
// either steps to its solution and drops the limit with the most negative Lagrange multiplier,
// or steps as far as the limits allow and adds the limit it hits. Fixed-size Eigen storage
// (capacity kMaxThrusters), no heap allocation, no exceptions, no I/O.
//
// Determinism: the command returned on convergence is computed afresh from the final working set
// (the free thrusters' QR solve with the fixed ones at their limits), never as an accumulation of
// steps, so it depends only on tau and that set: a warm start that converges to the same set
// gives the same bits. When max_iterations is reached first, the result is the last iterate (a
// feasible point, clamped to the limits once more, finite), with converged = false.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "rovsmc/names.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

/// How tau becomes thruster commands.
enum class AllocationMethod {
  pseudoinverse,  ///< clamp(B+ tau): the paper's; the default
  wls,            ///< bounded weighted least squares, active set
};

/// The methods' names (scenario key `thrusters.allocation.method`).
inline constexpr std::array<Named<AllocationMethod>, 2> kAllocationMethods{{
    {"pseudoinverse", AllocationMethod::pseudoinverse},
    {"wls", AllocationMethod::wls},
}};

constexpr const auto& names_table(AllocationMethod) {
  return kAllocationMethods;
}

/// The method's name.
constexpr const char* name(AllocationMethod method) {
  return name_of(kAllocationMethods, method);
}

/// The method named `text`, or nothing.
constexpr std::optional<AllocationMethod> allocation_method_named(std::string_view text) {
  return value_named(kAllocationMethods, text);
}

/// `thrusters.allocation` (docs/allocation.md). The weights and gamma are used by wls only.
struct AllocationParameters {
  AllocationMethod method = AllocationMethod::pseudoinverse;
  /// W_tau: surge X, sway Y, heave Z, yaw N; each > 0. A DOF weighted far above the others
  /// keeps its residual near zero when the demand saturates the thrusters.
  Vec4 dof_weights = Vec4::Ones();
  /// W_f, one per thruster (the first thruster_weight_count entries; all equal to entry 0 when
  /// thruster_weight_count is 0: one number for every thruster). Each > 0.
  ThrustVector thrust_weights = ThrustVector::Ones();
  int thrust_weight_count = 0;  ///< 0: one number (thrust_weights[0]) for all; else N
  /// gamma > 0: effort against residual. Small, so that a feasible tau is met to rounding
  /// (the residual is about gamma / sigma_min(W_tau B)^2 of |tau|).
  double gamma = 1e-12;
  /// Active-set iterations per solve, >= 1. Each iteration adds or drops one limit; from the
  /// pseudo-inverse's clamped set 2 N + a few suffice in practice (tests/test_allocation.cpp
  /// measures the largest count on random cases up to N = 12).
  int max_iterations = 100;

  /// W_f's value of thruster i.
  double thrust_weight(int i) const {
    return thrust_weight_count == 0 ? thrust_weights[0] : thrust_weights[i];
  }
};

/// The working set of the active-set method: each thruster's limit that is fixed in it
/// (-1: at its lower limit, +1: at its upper limit, 0: free). Explicit state: a caller that
/// warm-starts keeps it from one solve to the next.
struct AllocationWorkingSet {
  std::array<std::int8_t, kMaxThrusters> bound{};
};

/// One allocation: the commands and what it took.
struct AllocationResult {
  ThrustVector command = ThrustVector::Zero();  ///< f_cmd, within the limits, zero past N [N]
  int iterations = 0;     ///< active-set iterations (0: pseudoinverse, or a non-finite tau)
  bool converged = true;  ///< false: max_iterations reached, or tau not finite
};

/// The allocator of one thruster configuration: B (4 x N), B+, the limits and the parameters,
/// with what can be computed once (W_tau B, sqrt(gamma) W_f) computed in the constructor.
/// Immutable; allocate() is real-time safe and thread-safe.
class Allocator {
 public:
  /// `lower` and `upper` are each thruster's limits (-inf, +inf without saturation); `count`
  /// is N. The parameters must be valid (allocation_problem(); the scenario reader checks).
  Allocator(const AllocationMatrix& b, const AllocationInverse& b_pinv, const ThrustVector& lower,
            const ThrustVector& upper, int count, const AllocationParameters& parameters);

  const AllocationParameters& parameters() const { return parameters_; }

  /// f_cmd for tau. pseudoinverse: clamp(B+ tau). wls: cold-started, the initial working set
  /// being the limits that clamp(B+ tau) hits: a function of tau alone. The closed loop (in
  /// every RK4 stage) and the sampled kernel use this.
  AllocationResult allocate(const Vec4& tau) const noexcept {
    if (parameters_.method == AllocationMethod::pseudoinverse) [[likely]] {
      return pseudoinverse(tau);
    }
    return cold_wls(tau);
  }
  /// The same, wls warm-started from `working_set`, which is updated to the final working set
  /// (explicit state: a caller keeps it from one solve to the next); pseudoinverse leaves it
  /// alone. At a small gamma (the default 1e-12) the effort term is at the rounding level of
  /// the residual's gradient, and a warm start may keep a thruster at a limit that the cold
  /// start leaves free (the same B f and cost to rounding, other bits): docs/allocation.md.
  AllocationResult allocate(const Vec4& tau, AllocationWorkingSet& working_set) const noexcept {
    if (parameters_.method == AllocationMethod::pseudoinverse) [[likely]] {
      return pseudoinverse(tau);
    }
    return solve_wls(tau, working_set);
  }

  /// clamp(B+ tau), the pseudoinverse method's command, whatever the method.
  ThrustVector pseudoinverse_command(const Vec4& tau) const noexcept {
    return (b_pinv_ * tau).cwiseMax(lower_).cwiseMin(upper_);
  }
  /// The same into `command`, over the leading `Rows` rows (a multiple of 4, at least the
  /// thruster count; the rows past them are zero): the same bits.
  template <int Rows>
  [[gnu::always_inline]] void pseudoinverse_command(const Vec4& tau,
                                                    ThrustVector& command) const noexcept {
    static_assert(Rows % 4 == 0 && Rows <= kMaxThrusters);
    if constexpr (Rows == kMaxThrusters) {
      command = pseudoinverse_command(tau);
    } else {
      command.head<Rows>() = (b_pinv_.topRows<Rows>() * tau)
                                 .cwiseMax(lower_.head<Rows>())
                                 .cwiseMin(upper_.head<Rows>());
      command.tail<kMaxThrusters - Rows>().setZero();
    }
  }

  /// The limits clamp(B+ tau) hits, as a working set.
  AllocationWorkingSet pseudoinverse_set(const Vec4& tau) const noexcept;

 private:
  AllocationResult pseudoinverse(const Vec4& tau) const noexcept {
    AllocationResult r;
    r.command = pseudoinverse_command(tau);
    return r;
  }
  AllocationResult solve_wls(const Vec4& tau, AllocationWorkingSet& working_set) const noexcept;
  // wls from the working set of pseudoinverse_set(tau), B+ tau computed once for both.
  AllocationResult cold_wls(const Vec4& tau) const noexcept;
  // The active set from `working_set` with the clamped B+ tau `start`.
  AllocationResult active_set(const Vec4& tau, AllocationWorkingSet& working_set,
                              const ThrustVector& start) const noexcept;

  AllocationParameters parameters_;
  int count_;
  AllocationMatrix b_;
  AllocationInverse b_pinv_;
  ThrustVector lower_;
  ThrustVector upper_;
  AllocationMatrix weighted_b_;  // W_tau B
  ThrustVector regularization_;  // sqrt(gamma) W_f
  double weight_max_ = 0.0;      // the largest |W_tau B| and sqrt(gamma) W_f, for the tolerance
};

}  // namespace rovsmc
