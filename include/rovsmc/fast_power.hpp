// Fast powers for exponents that are whole sevenths: the seventh root and sig(x)^(n/7), for a
// double and for a packet of four lanes, bit for bit the same. The control law's |s|^(alpha),
// |s|^(2 - alpha) and |z|^phi (eqs. 37-41) go through these when the exponents are the paper's.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "rovsmc/packet.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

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

namespace detail {

/// The table of 2^(j/7), j = 0..6, for seventh_root_of_normal.
inline constexpr double kTwoToSevenths[7] = {1.0,
                                             1.1040895136738123,
                                             1.2190136542044754,
                                             1.3459001926323562,
                                             1.4859942891369484,
                                             1.640670712015276,
                                             1.8114473285278134};

inline double two_to_sevenths(std::uint64_t j) {
  return kTwoToSevenths[j];
}
[[gnu::always_inline]] inline packet::Real4 two_to_sevenths(const packet::Bits4& j) {
#if defined(__AVX2__) && !defined(__AVX512VL__)
  // AVX2 has no two-register permute of doubles: the table's halves as eight floats each, one
  // vpermps per half (double j is floats 2j, 2j + 1; the index's low three bits pick, so j and
  // j - 4 alike), and bit 2 of j chooses the half. Eight instructions, where GCC builds
  // __builtin_shuffle from twelve.
  struct Table {
    packet::Real4 low, high;
    packet::Bits4 odd;  // 1 << 32: the second float of each double
  };
  alignas(32) static constexpr Table kTable = {
      {kTwoToSevenths[0], kTwoToSevenths[1], kTwoToSevenths[2], kTwoToSevenths[3]},
      {kTwoToSevenths[4], kTwoToSevenths[5], kTwoToSevenths[6], 0.0},
      {1ull << 32, 1ull << 32, 1ull << 32, 1ull << 32}};
  const Table* t = packet::opaque(&kTable);
  const packet::Bits4 j2 = j + j;
  const __m256i index = std::bit_cast<__m256i>((j2 + (j2 << 32)) + t->odd);
  const __m256 low = _mm256_permutevar8x32_ps(std::bit_cast<__m256>(t->low), index);
  const __m256 high = _mm256_permutevar8x32_ps(std::bit_cast<__m256>(t->high), index);
  return std::bit_cast<packet::Real4>(_mm256_blendv_pd(
      std::bit_cast<__m256d>(low), std::bit_cast<__m256d>(high), std::bit_cast<__m256d>(j << 61)));
#elif defined(__clang__)
  return packet::Real4{kTwoToSevenths[j[0]], kTwoToSevenths[j[1]], kTwoToSevenths[j[2]],
                       kTwoToSevenths[j[3]]};
#else
  // A two-register permute (AVX-512: one vpermi2pd) instead of four loads.
  constexpr packet::Real4 kLow = {kTwoToSevenths[0], kTwoToSevenths[1], kTwoToSevenths[2],
                                  kTwoToSevenths[3]};
  constexpr packet::Real4 kHigh = {kTwoToSevenths[4], kTwoToSevenths[5], kTwoToSevenths[6], 0.0};
  return __builtin_shuffle(kLow, kHigh, std::bit_cast<packet::Mask4>(j));
#endif
}

/// e 9363 for e < 2^32. A 64-bit vector multiply is slow (AVX-512's vpmullq: 15 cycles) or
/// missing (AVX2): with AVX2 the 32 x 32 -> 64-bit vpmuludq, else shifts and additions
/// (9363 = 2^13 + 2^10 + 2^7 + 2^4 + 2^1 + 1). Exact either way.
template <class Bits>
[[gnu::always_inline]] inline Bits times_9363(const Bits& e) {
#if defined(__AVX2__)
  if constexpr (std::is_same_v<Bits, packet::Bits4>) {
    return std::bit_cast<Bits>(
        _mm256_mul_epu32(std::bit_cast<__m256i>(e), _mm256_set1_epi64x(9363)));
  }
#endif
  const Bits e9 = (e << 3) + e;
  return ((e9 << 10) + (e << 7)) + ((e9 << 1) + e);
}

/// The constants of seventh_root_of_normal, as values of its Real and Bits (a double or a
/// packet of four equal lanes).
template <class Real, class Bits>
struct SeventhRootConstants {
  static constexpr Real real(double v) {
    if constexpr (std::is_same_v<Real, double>) {
      return v;
    } else {
      return Real{v, v, v, v};
    }
  }
  static constexpr Bits bits(std::uint64_t v) {
    if constexpr (std::is_same_v<Bits, std::uint64_t>) {
      return v;
    } else {
      return Bits{v, v, v, v};
    }
  }
  Bits exponent_field = bits(0x7FFu);
  Bits six = bits(6u);
  Bits mantissa = bits(0x000F'FFFF'FFFF'FFFFull);
  Bits one_exponent = bits(std::uint64_t{1023} << 52);
  Bits bias = bits(1023u);
  Bits scale_bias = bits(876u);
  Real c0 = real(0.7010787819040938), c1 = real(0.6565584003994789);
  Real c2 = real(-0.7393008633693546), c3 = real(0.6649075812394486);
  Real c4 = real(-0.4227563282858268), c5 = real(0.18306868071028656);
  Real c6 = real(-0.05136579443202818), c7 = real(0.00842259891666954);
  Real c8 = real(-0.00061305318523133);
  Real one = real(1.0);
  Real one_seventh = real(1.0 / 7.0);
};

/// The constants for Real and Bits; for a packet behind packet::opaque (memory operands).
template <class Real, class Bits>
const SeventhRootConstants<Real, Bits>& seventh_root_constants() {
  alignas(32) static constexpr SeventhRootConstants<Real, Bits> kConstants{};
  if constexpr (std::is_same_v<Real, double>) {
    return kConstants;
  } else {
    return *packet::opaque(&kConstants);
  }
}

/// x^(1/7) for a normal double x > 0 (see seventh_root): one body for a double and for a
/// packet of four (Real = double, Bits = std::uint64_t; or packet::Real4, packet::Bits4), the
/// same operations in the same order, so the four lanes are four scalar roots bit for bit.
/// x = m 2^(7k + j), m in [1, 2), 0 <= j < 7, so x^(1/7) = 2^k y^(1/7) with y = m 2^j in
/// [1, 128): a degree-8 polynomial in m (Chebyshev fit, 3.8e-9) times 2^(j/7) estimates
/// y^(1/7), one Newton step on r^7 = y (error 3 e^2 < 5e-17) brings it to about 1 ulp, and 2^k
/// is exact. Written for a short dependency chain: the polynomial by Estrin's scheme, 1/y off
/// the critical path.
template <class Real, class Bits>
[[gnu::always_inline]] inline Real seventh_root_of_normal(const Real& x) {
  const SeventhRootConstants<Real, Bits>& c = seventh_root_constants<Real, Bits>();
  const auto bits = std::bit_cast<Bits>(x);
  // Biased exponent e + 1023 (the sign bit masked off, so any bit pattern gives j in [0, 7));
  // e + 1029 = 7 (k + 147) + j keeps the division unsigned. The quotient by 7 as a
  // multiplication (some tunings emit a slow div for a constant divisor), exact for every
  // exponent field (checked at compile time).
  const Bits biased = ((bits >> 52) & c.exponent_field) + c.six;
  static_assert([] {
    for (std::uint64_t e = 0; e < 2048u + 6u; ++e) {
      if ((e * 9363u) >> 16 != e / 7u) return false;
    }
    return true;
  }());
  const Bits quotient = times_9363(biased) >> 16;  // k + 147
  const Bits j = biased - ((quotient << 3) - quotient);
  const Bits fraction = bits & c.mantissa;
  const Real m = std::bit_cast<Real>(fraction | c.one_exponent);
  const Real y = std::bit_cast<Real>(fraction | ((c.bias + j) << 52));
  const Real m2 = m * m;
  const Real m4 = m2 * m2;
  const Real p01 = c.c0 + c.c1 * m;
  const Real p23 = c.c2 + c.c3 * m;
  const Real p45 = c.c4 + c.c5 * m;
  const Real p67 = c.c6 + c.c7 * m;
  const Real m_root = (p01 + p23 * m2) + (p45 + p67 * m2) * m4 + c.c8 * (m4 * m4);
  const Real r = m_root * two_to_sevenths(j);
  // Newton on f(r) = r^7 - y: r - r (r^7 / y - 1) / 7, with r^7 / y = r^4 (r^2 (r / y)).
  const Real r2 = r * r;
  const Real ratio = (r2 * r2) * (r2 * (r * (c.one / y)));
  // 2^k (a normal double built from its exponent bits) scales both terms exactly.
  const Real two_to_k = std::bit_cast<Real>((quotient + c.scale_bias) << 52);
  return (r * two_to_k) - ((r * c.one_seventh) * two_to_k) * (ratio - c.one);
}

/// |x|^(n/7) from a = |x| > 0 finite, root = a^(1/7) and n = 7q + m, 0 < m < 7: the fraction
/// |x|^(m/7) as root^m (m <= 3) or |x| / root^(7-m) (fewer roundings), then q factors of |x|.
/// Every partial result is a power of |x| between |x|^(m/7) and the result, so none overflows
/// or underflows unless the result does. One body for a double and a packet of four.
template <class Real>
[[gnu::always_inline]] inline Real power_in_sevenths_of_positive(const Real& a, const Real& r,
                                                                 int n) {
  Real power;
  switch (n % 7) {
    case 1:
      power = r;
      break;
    case 2:
      power = r * r;
      break;
    case 3:
      power = (r * r) * r;
      break;
    case 4:
      power = a / ((r * r) * r);
      break;
    case 5:
      power = a / (r * r);
      break;
    default:  // 6 (n is not a multiple of 7)
      power = a / r;
      break;
  }
  for (int q = n / 7; q > 0; --q) power = power * a;
  return power;
}

}  // namespace detail

/// x^(1/7) for a normal double x > 0 (see detail::seventh_root_of_normal).
inline double seventh_root_of_normal(double x) {
  return detail::seventh_root_of_normal<double, std::uint64_t>(x);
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

/// seventh_root of each lane (x >= 0), bit for bit the scalar one, without branches.
inline packet::Real4 seventh_root(const packet::Real4& x) {
  using packet::broadcast;
  const packet::Real4 smallest = broadcast(std::numeric_limits<double>::min());
  const packet::Mask4 subnormal = (x > broadcast(0.0)) & (x < smallest);
  const packet::Mask4 normal =
      (x >= smallest) & (x <= broadcast(std::numeric_limits<double>::max()));
  const packet::Real4 root = detail::seventh_root_of_normal<packet::Real4, packet::Bits4>(
      packet::select(subnormal, x * 0x1p112, x));
  return packet::select(normal, root, packet::select(subnormal, root * 0x1p-16, x));
}

/// |x|^(n/7) for magnitude = |x|, root = seventh_root(magnitude) and 0 < n < 28 not a multiple
/// of 7 (see detail::power_in_sevenths_of_positive). Within 8 ulp of the exact power wherever
/// that is a normal double (tested); 0, inf and NaN, and whole exponents, go to std::pow.
inline double power_in_sevenths(double magnitude, double root, int n) {
  if (!(magnitude > 0.0 && magnitude <= std::numeric_limits<double>::max()) || n % 7 == 0)
      [[unlikely]] {
    return std::pow(magnitude, static_cast<double>(n) / 7.0);
  }
  return detail::power_in_sevenths_of_positive(magnitude, root, n);
}

/// sig(x)^(n/7) = |x|^(n/7) sgn(x) from root = seventh_root(|x|) (see power_in_sevenths).
/// sig(+-0) = +0, as sig gives.
inline double sig_sevenths(double x, double root, int n) {
  return x == 0.0 ? 0.0 : std::copysign(power_in_sevenths(std::abs(x), root, n), x);
}

/// sig_sevenths of each lane with one n for all four, bit for bit the scalar one: the lanes
/// whose |x| is 0, inf or NaN (rare: the branch is predictable) are redone by the scalar path.
inline packet::Real4 sig_sevenths(const packet::Real4& x, const packet::Real4& root, int n) {
  const packet::Real4 magnitude = packet::abs(x);
  packet::Real4 out =
      packet::copysign(detail::power_in_sevenths_of_positive(magnitude, root, n), x);
  const packet::Mask4 special =
      ~((magnitude > packet::broadcast(0.0)) &
        (magnitude <= packet::broadcast(std::numeric_limits<double>::max())));
  if (packet::any(special) || n % 7 == 0) [[unlikely]] {
    for (int i = 0; i < 4; ++i) out[i] = sig_sevenths(x[i], root[i], n);
  }
  return out;
}

namespace detail {
/// True when every lane of `magnitude` (>= 0) is a normal double, DBL_MIN <= m <= DBL_MAX: the
/// lanes where seventh_root and sig_sevenths meet none of their special cases.
inline bool all_normal(const packet::Real4& magnitude) {
  struct Limits {
    packet::Real4 smallest, largest;
  };
  alignas(32) static constexpr Limits kLimits = {
      packet::broadcast(std::numeric_limits<double>::min()),
      packet::broadcast(std::numeric_limits<double>::max())};
  const Limits* l = packet::opaque(&kLimits);
  return packet::all((magnitude >= l->smallest) & (magnitude <= l->largest));
}
}  // namespace detail

/// sig(x)^(n/7) per lane, the root taken here: bit for bit
/// sig_sevenths(x, seventh_root(|x|), n). When every |x| is a normal double (one test; every
/// stage of a run but the rare exact zero) the special cases of both are skipped. Inline, so
/// that a constant n folds into the operations it selects.
[[gnu::always_inline]] inline packet::Real4 sig_sevenths(const packet::Real4& x, int n) {
  const packet::Real4 magnitude = packet::abs(x);
  if (n % 7 != 0 && detail::all_normal(magnitude)) [[likely]] {
    const packet::Real4 root =
        detail::seventh_root_of_normal<packet::Real4, packet::Bits4>(magnitude);
    return packet::copysign(detail::power_in_sevenths_of_positive(magnitude, root, n), x);
  }
  return sig_sevenths(x, seventh_root(magnitude), n);
}

/// sig(x)^(n/7) and sig(x)^(m/7) per lane from one seventh root, as sig_sevenths(x, n) and
/// sig_sevenths(x, m).
[[gnu::always_inline]] inline void sig_sevenths(const packet::Real4& x, int n, int m,
                                                packet::Real4& x_n, packet::Real4& x_m) {
  const packet::Real4 magnitude = packet::abs(x);
  if (n % 7 != 0 && m % 7 != 0 && detail::all_normal(magnitude)) [[likely]] {
    const packet::Real4 root =
        detail::seventh_root_of_normal<packet::Real4, packet::Bits4>(magnitude);
    x_n = packet::copysign(detail::power_in_sevenths_of_positive(magnitude, root, n), x);
    x_m = packet::copysign(detail::power_in_sevenths_of_positive(magnitude, root, m), x);
    return;
  }
  const packet::Real4 root = seventh_root(magnitude);
  x_n = sig_sevenths(x, root, n);
  x_m = sig_sevenths(x, root, m);
}

}  // namespace rovsmc
