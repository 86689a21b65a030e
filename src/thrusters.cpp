#include "rovsmc/thrusters.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace rovsmc {

namespace {

constexpr const char* kDofNames[kDof] = {"surge (X)", "sway (Y)", "heave (Z)", "yaw (N)"};

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// d / |d|; a direction already of unit length (to rounding) is kept as written, so that a
// layout copied from eq. (7)'s cosines and sines gives eq. (7)'s B.
Vec3 unit(const Vec3& d) {
  const double n2 = d.squaredNorm();
  if (std::abs(n2 - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon()) return d;
  return d / std::sqrt(n2);
}

// B+ = B^T (B B^T)^-1 of the first N columns, with fixed-size matrices of that N: for the
// paper's five the same operations, in the same order, as the fixed 4 x 5 code before layouts.
template <int N>
AllocationInverse pseudoinverse_of(const AllocationMatrix& b) {
  const Eigen::Matrix<double, kDof, N> bn = b.template leftCols<N>();
  const Eigen::Matrix<double, N, kDof> x = bn.transpose() * (bn * bn.transpose()).inverse();
  AllocationInverse out = AllocationInverse::Zero();
  out.template topRows<N>() = x;
  return out;
}

template <int... N>
AllocationInverse pseudoinverse(const AllocationMatrix& b, int count,
                                std::integer_sequence<int, N...>) {
  AllocationInverse out = AllocationInverse::Constant(std::numeric_limits<double>::quiet_NaN());
  ((count == N + 1 ? (out = pseudoinverse_of<N + 1>(b), 0) : 0), ...);
  return out;
}

}  // namespace

Eigen::Matrix<double, kDof, 5> allocation_matrix(double a, double l) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix<double, kDof, 5> b;
  // clang-format off
  b <<  c,  c, -c, -c, 0.0,
       -s,  s,  s, -s, 0.0,
      0.0, 0.0, 0.0, 0.0, 1.0,
       -l,  l, -l,  l, 0.0;
  // clang-format on
  return b;
}

AllocationMatrix allocation_matrix(const std::vector<ThrusterSpec>& layout) {
  AllocationMatrix b = AllocationMatrix::Zero();
  const int n = std::min<int>(static_cast<int>(layout.size()), kMaxThrusters);
  for (int i = 0; i < n; ++i) {
    const Vec3& r = layout[static_cast<std::size_t>(i)].position;
    const Vec3& d = layout[static_cast<std::size_t>(i)].direction;
    // + 0.0: a zero moment prints as 0, not -0 (the sum is otherwise unchanged).
    b.col(i) << d.x(), d.y(), d.z(), r.x() * d.y() - r.y() * d.x() + 0.0;
  }
  return b;
}

std::vector<ThrusterSpec> resolved_layout(const ThrusterParameters& p) {
  std::vector<ThrusterSpec> out;
  if (!p.layout.empty()) {
    out = p.layout;
    for (ThrusterSpec& t : out) t.direction = unit(t.direction);
    return out;
  }
  const auto b = allocation_matrix(p.angle_deg * std::numbers::pi / 180.0, p.lever_arm);
  for (int i = 0; i < 5; ++i) {
    ThrusterSpec t;
    t.name = "u" + std::to_string(i + 1);
    t.direction = b.col(i).head<3>();
    // On the line of thrust at the distance |moment| from the origin: r = m (d_y, -d_x, 0)
    // gives r_x d_y - r_y d_x = m (d_x^2 + d_y^2) = m.
    const double m = b(3, i);
    t.position = Vec3(m * t.direction.y(), -m * t.direction.x(), 0.0);
    t.max_forward = p.max_forward;
    t.max_backward = p.max_backward;
    t.time_constant = p.time_constant;
    out.push_back(std::move(t));
  }
  return out;
}

namespace {

// "a", "a and b", "a, b and c".
std::string listed_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
    out += names[i];
  }
  return out;
}

}  // namespace

AllocationRank allocation_rank(const AllocationMatrix& b, int count) {
  using Matrix = Eigen::Matrix<double, kDof, Eigen::Dynamic, 0, kDof, kMaxThrusters>;
  const Matrix m = b.leftCols(count);
  AllocationRank out;
  const Eigen::JacobiSVD<Matrix> full(m);
  out.singular_values.setZero();
  out.singular_values.head(full.singularValues().size()) = full.singularValues();
  const double largest = out.singular_values[0];
  const double tolerance = 1e-9 * largest;
  out.rank = 0;
  for (int k = 0; k < kDof; ++k) out.rank += largest > 0.0 && out.singular_values[k] > tolerance;
  // A zero row: no thruster pushes along that DOF at all. Taken apart first, since the SVD's
  // null vectors of a null space of dimension > 1 may mix it with a dependent pair.
  std::vector<std::string> zero, dependent;
  std::vector<int> rows;
  for (int j = 0; j < kDof; ++j) {
    if (m.row(j).cwiseAbs().maxCoeff() <= tolerance || largest == 0.0) {
      zero.emplace_back(kDofNames[j]);
      out.unactuated.push_back(Vec4::Unit(j));
    } else {
      rows.push_back(j);
    }
  }
  // The other rows: a combination of them that B f cannot make (their rows are dependent).
  if (!rows.empty() && out.rank < kDof) {
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kDof, kMaxThrusters>;
    Rows r(static_cast<Eigen::Index>(rows.size()), count);
    for (std::size_t i = 0; i < rows.size(); ++i)
      r.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
    const Eigen::JacobiSVD<Rows> svd(r, Eigen::ComputeFullU);
    std::array<bool, kDof> lacking{};
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(rows.size()); ++k) {
      const double sigma = k < svd.singularValues().size() ? svd.singularValues()[k] : 0.0;
      if (sigma > tolerance) continue;
      Vec4 direction = Vec4::Zero();
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const double u = svd.matrixU()(static_cast<Eigen::Index>(i), k);
        direction[rows[i]] = u;
        if (std::abs(u) > 0.1) lacking[static_cast<std::size_t>(rows[i])] = true;
      }
      // The sign that makes the largest component positive, for a stable report.
      Eigen::Index big = 0;
      direction.cwiseAbs().maxCoeff(&big);
      out.unactuated.push_back(direction[big] < 0.0 ? Vec4(-direction) : direction);
    }
    for (int j = 0; j < kDof; ++j) {
      if (lacking[static_cast<std::size_t>(j)]) dependent.emplace_back(kDofNames[j]);
    }
  }
  if (!zero.empty()) {
    out.problem = listed_names(zero) + " cannot be actuated (" +
                  (zero.size() == 1 ? "its row of B is zero" : "their rows of B are zero") +
                  ": no thruster acts along " + (zero.size() == 1 ? "it" : "them") + ")";
  }
  if (!dependent.empty()) {
    out.problem += (out.problem.empty() ? "" : "; ") + listed_names(dependent) +
                   " cannot be actuated independently (their rows of B are linearly dependent)";
  }
  return out;
}

std::optional<LayoutProblem> layout_problem(const ThrusterParameters& p) {
  const auto& l = p.layout;
  const int weights = p.allocation.thrust_weight_count;
  const std::size_t count = l.empty() ? 5 : l.size();
  if (weights != 0 && static_cast<std::size_t>(weights) != count && count <= kMaxThrusters) {
    return LayoutProblem{
        -1, "allocation.thrust_weights",
        std::to_string(weights) + " weights for " + std::to_string(count) + " thrusters",
        "one number for every thruster, or a list of one per thruster (" + std::to_string(count) +
            ")"};
  }
  if (l.empty()) return std::nullopt;  // the paper's shortcut
  if (static_cast<int>(l.size()) > kMaxThrusters) {
    return LayoutProblem{-1, "layout", std::to_string(l.size()) + " thrusters",
                         "1 to " + std::to_string(kMaxThrusters) + " thrusters"};
  }
  const auto at = [](std::size_t i, const char* key) {
    return "layout[" + std::to_string(i) + "]." + key;
  };
  for (std::size_t i = 0; i < l.size(); ++i) {
    const ThrusterSpec& t = l[i];
    const int index = static_cast<int>(i);
    if (!valid_name(t.name)) {
      return LayoutProblem{index, at(i, "name"), "'" + t.name + "' is not a valid name",
                           "a non-empty name of letters, digits, '_' and '-'"};
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (l[j].name == t.name) {
        return LayoutProblem{index, at(i, "name"),
                             "'" + t.name + "' is also thruster " + std::to_string(j) + "'s name",
                             "a name used once in the layout"};
      }
    }
    if (!t.position.allFinite()) {
      return LayoutProblem{index, at(i, "position"), "not finite", "three finite numbers [m]"};
    }
    if (!t.direction.allFinite() || t.direction.squaredNorm() == 0.0) {
      return LayoutProblem{
          index, at(i, "direction"),
          t.direction.allFinite() ? "the zero vector has no direction" : "not finite",
          "three finite numbers, not all zero (normalized when read)"};
    }
    if (!(std::isfinite(t.max_forward) && t.max_forward > 0.0)) {
      return LayoutProblem{index, at(i, "max_forward"), "not > 0", "max_forward > 0 [N]"};
    }
    if (!(std::isfinite(t.max_backward) && t.max_backward < 0.0)) {
      return LayoutProblem{index, at(i, "max_backward"), "not < 0", "max_backward < 0 [N]"};
    }
    if (!(std::isfinite(t.time_constant) && t.time_constant > 0.0)) {
      return LayoutProblem{index, at(i, "time_constant"), "not > 0", "time_constant > 0 [s]"};
    }
  }
  const std::vector<ThrusterSpec> resolved = resolved_layout(p);
  const AllocationRank rank =
      allocation_rank(allocation_matrix(resolved), static_cast<int>(resolved.size()));
  if (rank.rank < kDof) {
    return LayoutProblem{-1, "layout", "B does not have rank 4: " + rank.problem,
                         "thrusters whose forces and yaw moments span surge, sway, heave and yaw",
                         /*rank_deficient=*/true};
  }
  return std::nullopt;
}

Thrusters::Thrusters(const ThrusterParameters& p)
    : parameters_(p),
      count_(p.layout.empty() ? 5 : static_cast<int>(p.layout.size())),
      bucket_(thruster_bucket(count_)),
      b_(AllocationMatrix::Zero()),
      lower_(ThrustVector::Constant(-std::numeric_limits<double>::infinity())),
      upper_(ThrustVector::Constant(std::numeric_limits<double>::infinity())),
      inverse_time_constant_(ThrustVector::Zero()),
      allocator_(b_, AllocationInverse::Zero(), lower_, upper_, 0, p.allocation) {
  if (const auto problem = layout_problem(p)) {
    throw std::invalid_argument("thrusters." + problem->key + ": " + problem->problem +
                                "; allowed: " + problem->allowed);
  }
  // The paper's shortcut builds nothing on the heap (a sampled simulation constructs its kernel,
  // and so these thrusters, inside simulate()).
  if (p.layout.empty()) {
    // eq. (7) exactly, not through the list's geometry (which rounds the moment arms).
    b_.leftCols<5>() =
        rovsmc::allocation_matrix(p.angle_deg * std::numbers::pi / 180.0, p.lever_arm);
  } else {
    b_ = rovsmc::allocation_matrix(resolved_layout(p));
  }
  b_pinv_ = pseudoinverse(b_, count_, std::make_integer_sequence<int, kMaxThrusters>{});
  for (int i = 0; i < count_; ++i) {
    const bool listed = !p.layout.empty();
    const auto& t = listed ? p.layout[static_cast<std::size_t>(i)] : ThrusterSpec{};
    if (p.saturate) {
      lower_[i] = listed ? t.max_backward : p.max_backward;
      upper_[i] = listed ? t.max_forward : p.max_forward;
    }
    inverse_time_constant_[i] = 1.0 / (listed ? t.time_constant : p.time_constant);
  }
  allocator_ = Allocator(b_, b_pinv_, lower_, upper_, count_, p.allocation);
}

// The LP max / min c f subject to A f = 0, lo <= f <= hi, with c row `dof` of B and A its other
// three rows, solved by enumerating the vertices of the feasible polytope. The polytope is
// bounded (the box) and not empty (f = 0), so both optima are attained at vertices. At a vertex
// the thrusters strictly inside their limits have linearly independent columns of A (else the
// point could move both ways along a null direction of A), so at most 3 of them; and as A has
// rank 3 (B has rank 4), they extend to a basis: 3 columns with a non-singular A_B, every other
// thruster at one of its limits. Enumerating every basis and every choice of limits for the
// rest (solving A_B f_B = -A_N f_N, kept when f_B is within its limits) therefore visits every
// vertex: the result is the exact optimum up to rounding, for any layout (a symmetric layout's
// pseudo-inverse direction is not optimal in general). C(N, 3) 2^(N - 3) <= 112640 solves.
DofRange dof_range(const Thrusters& thrusters, int dof) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  DofRange range;
  if (!thrusters.parameters().saturate) {
    range.min = -kInfinity;
    range.max = kInfinity;
    return range;
  }
  const int n = thrusters.count();
  const AllocationMatrix& b = thrusters.allocation_matrix();
  const ThrustVector& lo = thrusters.lower_limits();
  const ThrustVector& hi = thrusters.upper_limits();
  Eigen::Matrix<double, 3, kMaxThrusters> a;  // the other three DOF
  for (int r = 0, k = 0; r < kDof; ++r) {
    if (r != dof) a.row(k++) = b.row(r);
  }
  double scale = 0.0;
  for (int i = 0; i < n; ++i) scale = std::max({scale, std::abs(lo[i]), std::abs(hi[i])});
  const double tolerance = 1e-9 * scale;
  range.min = kInfinity;
  range.max = -kInfinity;
  std::array<int, kMaxThrusters> rest{};
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Matrix3d a_basis;
        a_basis << a.col(i), a.col(j), a.col(k);
        const double size = a_basis.cwiseAbs().maxCoeff();
        if (!(std::abs(a_basis.determinant()) > 1e-12 * size * size * size)) continue;
        const Eigen::Matrix3d inverse = a_basis.inverse();
        int m = 0;
        for (int t = 0; t < n; ++t) {
          if (t != i && t != j && t != k) rest[static_cast<std::size_t>(m++)] = t;
        }
        for (unsigned limits = 0; limits < (1u << m); ++limits) {
          ThrustVector f = ThrustVector::Zero();
          for (int t = 0; t < m; ++t) {
            const int index = rest[static_cast<std::size_t>(t)];
            f[index] = (limits >> t) & 1u ? hi[index] : lo[index];
          }
          const Eigen::Vector3d f_basis = -(inverse * (a.leftCols(n) * f.head(n)));
          const std::array<int, 3> basis = {i, j, k};
          bool inside = true;
          for (int t = 0; t < 3; ++t) {
            const int index = basis[static_cast<std::size_t>(t)];
            inside = inside && f_basis[t] >= lo[index] - tolerance &&
                     f_basis[t] <= hi[index] + tolerance;
            f[index] = f_basis[t];
          }
          if (!inside) continue;
          const double value = b.row(dof).head(n).dot(f.head(n));
          if (value > range.max) range = {range.min, value, range.min_thrust, f};
          if (value < range.min) range = {value, range.max, f, range.max_thrust};
        }
      }
    }
  }
  return range;
}

}  // namespace rovsmc
