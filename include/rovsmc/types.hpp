// Fixed-size vector and matrix types, and the element-wise nonlinearities of the paper.
//
// Every 4-vector is ordered as the paper's 4-DOF model: earth-fixed (x, y, z, psi) for
// positions, body-fixed (u, v, w, r) for velocities and forces (X, Y, Z, N).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace rovsmc {

inline constexpr int kDof = 4;        ///< degrees of freedom: surge, sway, heave, yaw
inline constexpr int kThrusters = 5;  ///< four horizontal thrusters and one vertical

using Vec4 = Eigen::Matrix<double, kDof, 1>;
using Vec5 = Eigen::Matrix<double, kThrusters, 1>;
using Mat4 = Eigen::Matrix<double, kDof, kDof>;
using Mat45 = Eigen::Matrix<double, kDof, kThrusters>;
using Mat54 = Eigen::Matrix<double, kThrusters, kDof>;

/// The vector (a, b, c, d), assembled in registers. In hot code GCC tends to build
/// Vec4(a, b, c, d) with four scalar stores and then read it back with one vector load, which
/// defeats store-to-load forwarding (a stall of tens of cycles); this builds the packed value
/// first and stores it once. Same numbers as Vec4(a, b, c, d).
inline Vec4 make_vec4(double a, double b, double c, double d) {
#if defined(__GNUC__)
  using Packet = double __attribute__((vector_size(4 * sizeof(double))));
  const Packet packet = {a, b, c, d};
  Vec4 out;
  std::memcpy(out.data(), &packet, sizeof packet);
  return out;
#else
  return Vec4(a, b, c, d);
#endif
}

/// sgn(x) with sgn(0) = 0 (the paper's convention).
inline double sgn(double x) {
  return (x > 0.0 ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0);
}

/// sig(x)^a = |x|^a sgn(x). sig(0)^a = 0 for every a; a = 1 returns x exactly.
inline double sig(double x, double a) {
  if (a == 1.0) return x;
  return x == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(x), a), x);
}

// ---------------------------------------------------------------------------------------------
// Fast powers for exponents that are whole sevenths. The paper's exponents are ratios of odd
// integers with one denominator, alpha = 9/7, 2 - alpha = 5/7, phi = 3/7 (Table II): from one
// seventh root r = |x|^(1/7) each is a multiplication or two, |x|^(9/7) = |x| r^2,
// |x|^(5/7) = |x| / r^2, |x|^(3/7) = r^2 r, instead of a call to std::pow. Any other exponent
// keeps std::pow (see sig).

/// n when `a` is exactly the double nearest n/7 for an integer 0 < n < 28 that is not a
/// multiple of 7 (9.0 / 7.0 gives 9); 0 for every other exponent, which then goes to std::pow.
/// (2.0 - 9.0 / 7.0 is not the double nearest 5/7: the control law derives 2 - alpha's
/// sevenths from alpha's.)
inline int exponent_in_sevenths(double a) {
  for (int n = 1; n < 28; ++n) {
    if (n % 7 != 0 && a == static_cast<double>(n) / 7.0) return n;
  }
  return 0;
}

/// x^(1/7) for a normal double x > 0 (see seventh_root). x = m 2^(7k + j), m in [1, 2),
/// 0 <= j < 7, so x^(1/7) = 2^k y^(1/7) with y = m 2^j in [1, 128): a degree-8 polynomial in m
/// (Chebyshev fit, 3.8e-9) times 2^(j/7) estimates y^(1/7), one Newton step on r^7 = y (error
/// 3 e^2 < 5e-17) brings it to about 1 ulp, and 2^k is exact. Written for a short dependency
/// chain: the polynomial by Estrin's scheme, 1/y off the critical path.
inline double seventh_root_of_normal(double x) {
  constexpr std::uint64_t kMantissa = 0x000F'FFFF'FFFF'FFFFull;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  // Biased exponent e + 1023; e + 1029 = 7 (k + 147) + j keeps the division unsigned. The
  // quotient by 7 as a multiplication (some tunings emit a slow div for a constant divisor),
  // exact for every exponent (checked at compile time).
  const auto biased = static_cast<std::uint32_t>(bits >> 52) + 6u;
  static_assert([] {
    for (std::uint32_t e = 0; e < 2048u + 6u; ++e) {
      if ((e * 9363u) >> 16 != e / 7u) return false;
    }
    return true;
  }());
  const std::uint32_t quotient = (biased * 9363u) >> 16;  // k + 147
  const std::uint32_t j = biased - 7u * quotient;
  const double m = std::bit_cast<double>((bits & kMantissa) | (std::uint64_t{1023} << 52));
  const double y = std::bit_cast<double>((bits & kMantissa) | (std::uint64_t{1023 + j} << 52));
  const double m2 = m * m;
  const double m4 = m2 * m2;
  const double p01 = 0.7010787819040938 + 0.6565584003994789 * m;
  const double p23 = -0.7393008633693546 + 0.6649075812394486 * m;
  const double p45 = -0.4227563282858268 + 0.18306868071028656 * m;
  const double p67 = -0.05136579443202818 + 0.00842259891666954 * m;
  const double m_root = (p01 + p23 * m2) + (p45 + p67 * m2) * m4 + -0.00061305318523133 * (m4 * m4);
  static constexpr double kTwoToSevenths[7] = {1.0,
                                               1.1040895136738123,
                                               1.2190136542044754,
                                               1.3459001926323562,
                                               1.4859942891369484,
                                               1.640670712015276,
                                               1.8114473285278134};  // 2^(j/7)
  const double r = m_root * kTwoToSevenths[j];
  // Newton on f(r) = r^7 - y: r - r (r^7 / y - 1) / 7, with r^7 / y = r^4 (r^2 (r / y)).
  const double r2 = r * r;
  const double ratio = (r2 * r2) * (r2 * (r * (1.0 / y)));
  // 2^k (a normal double built from its exponent bits) scales both terms exactly.
  const double two_to_k = std::bit_cast<double>(std::uint64_t{quotient + 876u} << 52);
  return (r * two_to_k) - ((r * (1.0 / 7.0)) * two_to_k) * (ratio - 1.0);
}

/// x^(1/7) for x >= 0, within 2 ulp (tested against a long-double powl); +0, +inf and NaN map
/// to themselves, subnormals are scaled into the normal range first.
inline double seventh_root(double x) {
  if (x >= std::numeric_limits<double>::min() && x <= std::numeric_limits<double>::max())
      [[likely]] {
    return seventh_root_of_normal(x);
  }
  if (x > 0.0 && x < std::numeric_limits<double>::min()) {
    return seventh_root_of_normal(x * 0x1p112) * 0x1p-16;  // (x 2^112)^(1/7) = x^(1/7) 2^16
  }
  return x;  // 0, inf, NaN (negative x is outside the contract)
}

/// |x|^(n/7) for magnitude = |x|, root = seventh_root(magnitude) and 0 < n < 28 not a multiple
/// of 7. With n = 7q + m: the fraction |x|^(m/7) as root^m (m <= 3) or |x| / root^(7-m) (fewer
/// roundings), then q factors of |x|. Every partial result is a power of |x| between |x|^(m/7)
/// and the result, so none overflows or underflows unless the result does. Within 8 ulp of the
/// exact power wherever that is a normal double (tested); 0, inf and NaN go to std::pow.
inline double power_in_sevenths(double magnitude, double root, int n) {
  const double a = magnitude;
  if (!(a > 0.0 && a <= std::numeric_limits<double>::max())) [[unlikely]] {
    return std::pow(a, static_cast<double>(n) / 7.0);
  }
  const double r = root;
  switch (n) {  // the exponents of a control law (n < 14) without arithmetic on n
    case 1:
      return r;
    case 2:
      return r * r;
    case 3:
      return (r * r) * r;
    case 4:
      return a / ((r * r) * r);
    case 5:
      return a / (r * r);
    case 6:
      return a / r;
    case 8:
      return r * a;
    case 9:
      return (r * r) * a;
    case 10:
      return ((r * r) * r) * a;
    case 11:
      return (a / ((r * r) * r)) * a;
    case 12:
      return (a / (r * r)) * a;
    case 13:
      return (a / r) * a;
    default:
      // Beyond 13: |x|^((n - 7)/7) |x|, down to the cases above; whole numbers go to std::pow.
      if (n > 14 && n % 7 != 0) return power_in_sevenths(a, r, n - 7) * a;
      return std::pow(a, static_cast<double>(n) / 7.0);
  }
}

/// sig(x)^(n/7) = |x|^(n/7) sgn(x) from root = seventh_root(|x|) (see power_in_sevenths).
/// sig(+-0) = +0, as sig gives.
inline double sig_sevenths(double x, double root, int n) {
  return x == 0.0 ? 0.0 : std::copysign(power_in_sevenths(std::abs(x), root, n), x);
}

/// sat(x) = x clamped to [-1, 1] (eq. 65's boundary-layer switching is sat(s / Delta)).
inline double sat(double x) {
  return std::clamp(x, -1.0, 1.0);
}

inline Vec4 sgn(const Vec4& x) {
  Vec4 out;
  for (int i = 0; i < kDof; ++i) out[i] = sgn(x[i]);
  return out;
}

/// Element-wise sig(x_i)^{a_i}.
inline Vec4 sig(const Vec4& x, const Vec4& a) {
  Vec4 out;
  for (int i = 0; i < kDof; ++i) out[i] = sig(x[i], a[i]);
  return out;
}

}  // namespace rovsmc
