#include "rovsmc/allocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace rovsmc {

namespace {

// A tau beyond this is scaled down to it, direction kept: the optimum of the box
// problem approaches a vertex as |tau| grows, long before 1e100, and the solve's squares stay
// far from overflow (the weights are at most 1e6, gamma at most 1e6: scenario ranges).
constexpr double kHuge = 1e100;

// x = argmin ||M x - y|| of the free thrusters' system, M = [W_tau B_F; sqrt(gamma) W_f,F]
// (4 + K rows, K columns, full column rank), by Householder QR, for K = 1 ... kMaxThrusters
// free thrusters fixed at compile time: every loop of fixed length, unrolled. Plain operations
// in a fixed order: the same bits on every machine for the same inputs (the build does not
// contract to FMA). The columns' updates of one reflection are independent, so they run side by
// side (each column's dot product still summed row by row, in the order of a column-by-column
// QR), with y as column K.
//
// The structure of M: below its top four rows it is diagonal, and the reflection of column j
// touches rows j ... 4 + j only (rows 4 + j + 1 on are still +0 in columns j and beyond, and row
// 4 + j is +0 past column j, so each dot product through row 4 + j ends in a +0 product and is
// not -0): the rows past 4 + j, whose products are +0 added to a sum that is not -0 and
// whose updates subtract +0 or -0 from +0 or from the diagonal, are left out; the result is the
// same bits as the full column-by-column QR over every row.
template <int K>
class FreeThrusterSystem {
 public:
  static constexpr int kRows = kDof + K;
  static constexpr int kColumns = K + 1;  // M and y

  // M's columns: W_tau B and sqrt(gamma) W_f of the thrusters free_index[0 ... K-1]; y's top:
  // `top`.
  FreeThrusterSystem(const AllocationMatrix& weighted_b, const ThrustVector& regularization,
                     const std::array<int, kMaxThrusters>& free_index, const Vec4& top) {
    for (int row = 0; row < kRows; ++row) {
      for (int c = 0; c < kColumns; ++c) m_[row][c] = 0.0;
    }
    for (int c = 0; c < K; ++c) {
      const int i = free_index[static_cast<std::size_t>(c)];
      for (int row = 0; row < kDof; ++row) m_[row][c] = weighted_b(row, i);
      m_[kDof + c][c] = regularization[i];
    }
    for (int row = 0; row < kDof; ++row) m_[row][K] = top[row];
  }

  // The least-squares solution into x[0 ... K-1].
  void solve(ThrustVector& x) {
    [&]<int... J>(std::integer_sequence<int, J...>) {
      (reflect<J>(), ...);
    }
    (std::make_integer_sequence<int, K>{});
    for (int j = K - 1; j >= 0; --j) {
      double v = m_[j][K];
      for (int c = j + 1; c < K; ++c) v -= m_[j][c] * x[c];
      x[j] = v / m_[j][j];
    }
  }

 private:
  // The Householder reflection of column J, applied to the columns after it and to y.
  template <int J>
  void reflect() {
    constexpr int kLast = kDof + J;  // the last row with an entry in column J
    double norm2 = 0.0;
    for (int i = J; i <= kLast; ++i) norm2 += m_[i][J] * m_[i][J];
    const double norm = std::sqrt(norm2);
    const double diagonal = m_[J][J];
    const double alpha = diagonal > 0.0 ? -norm : norm;
    // v = column J from row J with v_J = m(J, J) - alpha; H = I - 2 v v^T / (v^T v),
    // v^T v = 2 (norm^2 - alpha m(J, J)).
    const double vj = diagonal - alpha;
    const double vtv = norm2 - diagonal * diagonal + vj * vj;
    if (vtv > 0.0) {
      double dot[kColumns];
      for (int c = J + 1; c < kColumns; ++c) dot[c] = vj * m_[J][c];
      for (int i = J + 1; i <= kLast; ++i) {
        for (int c = J + 1; c < kColumns; ++c) dot[c] += m_[i][J] * m_[i][c];
      }
      for (int c = J + 1; c < kColumns; ++c) {
        dot[c] = 2.0 * dot[c] / vtv;  // s of column c
        m_[J][c] -= dot[c] * vj;
      }
      for (int i = J + 1; i <= kLast; ++i) {
        for (int c = J + 1; c < kColumns; ++c) m_[i][c] -= dot[c] * m_[i][J];
      }
    }
    m_[J][J] = alpha;
  }

  double m_[kRows][kColumns];  // row-major: one reflection's column updates are contiguous
};

// f.template operator()<K>() for K = k, 1 <= k <= Max.
template <int Max, class F>
void with_count(int k, F&& f) {
  [&]<int... K>(std::integer_sequence<int, K...>) {
    ((k == K + 1 && (f.template operator()<K + 1>(), true)) || ...);
  }
  (std::make_integer_sequence<int, Max>{});
}

// The free thrusters' solution x (k of them, 1 ... N) in the system of K = k.
template <int N>
void solve_free(int k, const AllocationMatrix& weighted_b, const ThrustVector& regularization,
                const std::array<int, kMaxThrusters>& free_index, const Vec4& top,
                ThrustVector& x) {
  with_count<N>(k, [&]<int K>() {
    FreeThrusterSystem<K>(weighted_b, regularization, free_index, top).solve(x);
  });
}

// What the active-set method reads of an Allocator.
struct ActiveSetData {
  const AllocationParameters& parameters;
  const AllocationMatrix& weighted_b;
  const ThrustVector& regularization;
  const ThrustVector& lower;
  const ThrustVector& upper;
  double weight_max;
};

// The active-set method on N thrusters (Allocator::active_set), N fixed at compile time: the
// loops over the thrusters of fixed length. (Out of line: one copy for the cold and the warm
// start.)
template <int N>
[[gnu::noinline]] AllocationResult active_set_of(const ActiveSetData& data, const Vec4& tau,
                                                 AllocationWorkingSet& working_set,
                                                 const ThrustVector& start) noexcept {
  AllocationResult r;
  constexpr int n = N;
  auto& bound = working_set.bound;
  if (!tau.allFinite()) {
    // No direction to follow: zero thrust (within every limit: lower < 0 < upper), and say so.
    r.converged = false;
    bound.fill(0);
    return r;
  }
  const double largest = tau.cwiseAbs().maxCoeff();
  const Vec4 d = data.parameters.dof_weights.cwiseProduct(  // W_tau tau
      largest > kHuge ? Vec4(tau * (kHuge / largest)) : tau);

  // A feasible start: the working set's thrusters at their limits (a limit that is infinite
  // cannot be active), the others at the clamped pseudo-inverse command `start`.
  ThrustVector f = ThrustVector::Zero();
  for (int i = 0; i < n; ++i) {
    auto& w = bound[static_cast<std::size_t>(i)];
    if (w < 0 && std::isfinite(data.lower[i])) {
      f[i] = data.lower[i];
    } else if (w > 0 && std::isfinite(data.upper[i])) {
      f[i] = data.upper[i];
    } else {
      w = 0;
      f[i] = std::isfinite(start[i]) ? start[i] : 0.0;
    }
  }
  for (int i = n; i < kMaxThrusters; ++i) bound[static_cast<std::size_t>(i)] = 0;

  const double weight_max = data.weight_max;

  std::array<int, kMaxThrusters> free_index;  // [0, k) in use
  ThrustVector x;
  ThrustVector candidate;
  for (int iteration = 1; iteration <= data.parameters.max_iterations; ++iteration) {
    // The free thrusters' problem, the fixed ones at their limits: min ||M x - y||, M =
    // [W_tau B_F; sqrt(gamma) W_f,F], y = [W_tau tau - W_tau B_W f_W; 0]. Computed from the
    // working set alone (not from f), so that the final command depends on nothing else.
    int k = 0;
    Vec4 top = d;
    candidate.setZero();
    for (int i = 0; i < n; ++i) {
      const int w = bound[static_cast<std::size_t>(i)];
      if (w == 0) {
        free_index[static_cast<std::size_t>(k++)] = i;
      } else {
        candidate[i] = w < 0 ? data.lower[i] : data.upper[i];
        top -= data.weighted_b.col(i) * candidate[i];
      }
    }
    if (k > 0) {
      solve_free<N>(k, data.weighted_b, data.regularization, free_index, top, x);
      for (int c = 0; c < k; ++c) candidate[free_index[static_cast<std::size_t>(c)]] = x[c];
    }

    // Within the limits: the optimum on this working set. Optimal overall when no fixed
    // thruster's Lagrange multiplier is negative (moving it off its limit would not help).
    double alpha = 1.0;
    int blocking = -1;
    for (int c = 0; c < k; ++c) {
      const int i = free_index[static_cast<std::size_t>(c)];
      const double step = candidate[i] - f[i];
      if (candidate[i] < data.lower[i] && step < 0.0) {
        const double a = (data.lower[i] - f[i]) / step;
        if (a < alpha) alpha = a, blocking = i;
      } else if (candidate[i] > data.upper[i] && step > 0.0) {
        const double a = (data.upper[i] - f[i]) / step;
        if (a < alpha) alpha = a, blocking = i;
      }
    }
    // (Over the N thrusters: past them the candidate is zero and the limits infinite.)
    bool within = true;
    for (int i = 0; i < n; ++i) {
      within &= !(candidate[i] < data.lower[i]) & !(candidate[i] > data.upper[i]);
    }
    if (blocking < 0 && within) {
      f = candidate;
      r.iterations = iteration;
      if (k == n) {  // no thruster at a limit: no multiplier to check, the optimum
        r.command = f;
        r.converged = true;
        return r;
      }
      // Gradient / 2 of the cost: (W_tau B)^T (W_tau B f - W_tau tau) + gamma W_f^2 f.
      // (The product of fixed depth N: the same sums as one of depth n read at run time, but
      // for the sign of a zero, which the comparisons below do not see.)
      const Vec4 residual = data.weighted_b.template leftCols<N>() * f.template head<N>() - d;
      double effort = 0.0;  // |f|_1 (a plain loop: GCC 12 cannot bound a head(n) reduction)
      for (int i = 0; i < n; ++i) effort += std::abs(f[i]);
      const double scale = weight_max * (d.cwiseAbs().maxCoeff() + weight_max * effort);
      // The multipliers' rounding is about eps * scale; the regularization's own multipliers
      // (gamma W_f^2 f, which pick the least effort among exact solutions) are far above it
      // for the allowed gamma >= 1e-14 only when gamma |W_f|^2 >> 64 eps |W_tau B|^2.
      const double tolerance = 64.0 * std::numeric_limits<double>::epsilon() * scale;
      int leaving = -1;
      double most_negative = -tolerance;
      for (int i = 0; i < n; ++i) {
        const int w = bound[static_cast<std::size_t>(i)];
        if (w == 0) continue;
        const double gradient = data.weighted_b.col(i).dot(residual) +
                                data.regularization[i] * data.regularization[i] * f[i];
        const double multiplier = w < 0 ? gradient : -gradient;
        if (multiplier < most_negative) most_negative = multiplier, leaving = i;
      }
      if (leaving < 0) {
        r.command = f;
        r.converged = true;
        return r;
      }
      bound[static_cast<std::size_t>(leaving)] = 0;
      continue;
    }
    if (blocking < 0) {
      // Infeasible only through rounding at a limit (a step of zero length): fix the worst one.
      double worst = 0.0;
      for (int c = 0; c < k; ++c) {
        const int i = free_index[static_cast<std::size_t>(c)];
        const double out = std::max(data.lower[i] - candidate[i], candidate[i] - data.upper[i]);
        if (out > worst) worst = out, blocking = i;
      }
      alpha = 0.0;
    }
    for (int c = 0; c < k; ++c) {
      const int i = free_index[static_cast<std::size_t>(c)];
      f[i] += alpha * (candidate[i] - f[i]);
    }
    f = f.cwiseMax(data.lower).cwiseMin(data.upper);
    const bool at_lower = candidate[blocking] < data.lower[blocking];
    bound[static_cast<std::size_t>(blocking)] = at_lower ? -1 : 1;
    f[blocking] = at_lower ? data.lower[blocking] : data.upper[blocking];
    r.iterations = iteration;
  }
  // The bound was reached: the last iterate, feasible by construction.
  r.command = f.cwiseMax(data.lower).cwiseMin(data.upper);  // zero past N, as f is
  r.converged = false;
  return r;
}

}  // namespace

Allocator::Allocator(const AllocationMatrix& b, const AllocationInverse& b_pinv,
                     const ThrustVector& lower, const ThrustVector& upper, int count,
                     const AllocationParameters& parameters)
    : parameters_(parameters),
      count_(count),
      b_(b),
      b_pinv_(b_pinv),
      lower_(lower),
      upper_(upper),
      weighted_b_(AllocationMatrix::Zero()),
      regularization_(ThrustVector::Zero()) {
  const double root_gamma = std::sqrt(parameters.gamma);
  for (int i = 0; i < count_; ++i) {
    weighted_b_.col(i) = parameters.dof_weights.cwiseProduct(b_.col(i));
    regularization_[i] = root_gamma * parameters.thrust_weight(i);
  }
  for (int i = 0; i < count_; ++i) {
    weight_max_ = std::max(weight_max_, weighted_b_.col(i).cwiseAbs().maxCoeff());
    weight_max_ = std::max(weight_max_, regularization_[i]);
  }
}

AllocationWorkingSet Allocator::pseudoinverse_set(const Vec4& tau) const noexcept {
  AllocationWorkingSet set;
  const ThrustVector f = b_pinv_ * tau;
  for (int i = 0; i < count_; ++i) {
    if (f[i] <= lower_[i]) set.bound[static_cast<std::size_t>(i)] = -1;
    if (f[i] >= upper_[i]) set.bound[static_cast<std::size_t>(i)] = 1;
  }
  return set;
}

AllocationResult Allocator::cold_wls(const Vec4& tau) const noexcept {
  // pseudoinverse_set(tau) and solve_wls's start, from one B+ tau.
  const ThrustVector f = b_pinv_ * tau;
  const ActiveSetData data{parameters_, weighted_b_, regularization_, lower_, upper_, weight_max_};
  AllocationResult r;
  with_count<kMaxThrusters>(count_, [&]<int N>() {
    AllocationWorkingSet set;
    for (int i = 0; i < N; ++i) {
      set.bound[static_cast<std::size_t>(i)] = f[i] >= upper_[i] ? 1 : f[i] <= lower_[i] ? -1 : 0;
    }
    r = active_set_of<N>(data, tau, set, f.cwiseMax(lower_).cwiseMin(upper_));
  });
  return r;
}

AllocationResult Allocator::solve_wls(const Vec4& tau,
                                      AllocationWorkingSet& working_set) const noexcept {
  return active_set(tau, working_set, (b_pinv_ * tau).cwiseMax(lower_).cwiseMin(upper_));
}

AllocationResult Allocator::active_set(const Vec4& tau, AllocationWorkingSet& working_set,
                                       const ThrustVector& start) const noexcept {
  const ActiveSetData data{parameters_, weighted_b_, regularization_, lower_, upper_, weight_max_};
  AllocationResult r;
  with_count<kMaxThrusters>(count_,
                            [&]<int N>() { r = active_set_of<N>(data, tau, working_set, start); });
  return r;
}

}  // namespace rovsmc
