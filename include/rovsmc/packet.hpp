// Four doubles as one value: the four DOF of a per-DOF nonlinearity (sgn, sat, sig^(n/7))
// evaluated together and without branches. In the sliding mode the signs of s, eta_tilde and z
// flip from one RK4 stage to the next, so a branch per DOF is mispredicted about half the time;
// a lane select costs the same whatever the sign. A thin layer over the vector extension of
// GCC and Clang: one AVX register with -march=native, two SSE2 registers without. The
// operations below are the scalar ones of types.hpp lane by lane, bit for bit (tested).
#pragma once

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <cstring>
#if defined(__AVX__)
#include <immintrin.h>
#endif

#if !defined(__GNUC__)
#error "rovsmc needs the GCC/Clang vector extension (packet.hpp): build with GCC or Clang"
#endif

namespace rovsmc::packet {

/// Four doubles, one per DOF in the order of Vec4.
using Real4 = double __attribute__((vector_size(4 * sizeof(double))));
/// A lane mask as comparisons return it: all bits set (-1) where true, 0 where false.
using Mask4 = std::int64_t __attribute__((vector_size(4 * sizeof(double))));
/// The bit patterns of a Real4.
using Bits4 = std::uint64_t __attribute__((vector_size(4 * sizeof(double))));

/// Four consecutive doubles from `p` (any alignment).
inline Real4 load(const double* p) {
  Real4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

inline Real4 load(const Eigen::Matrix<double, 4, 1>& v) {
  Real4 p;
  std::memcpy(&p, v.data(), sizeof p);
  return p;
}

inline Eigen::Matrix<double, 4, 1> to_vec4(const Real4& p) {
  Eigen::Matrix<double, 4, 1> v;
  std::memcpy(v.data(), &p, sizeof p);
  return v;
}

inline constexpr Real4 broadcast(double a) {
  return Real4{a, a, a, a};
}

inline Bits4 bits(const Real4& x) {
  return std::bit_cast<Bits4>(x);
}
inline Real4 from_bits(const Bits4& b) {
  return std::bit_cast<Real4>(b);
}

/// Lane i of a where mask i is true, else of b.
inline Real4 select(const Mask4& mask, const Real4& a, const Real4& b) {
  const Bits4 m = std::bit_cast<Bits4>(mask);
  return from_bits((bits(a) & m) | (bits(b) & ~m));
}

/// The lanes' sign bits as bits 0-3 of an integer (with AVX one vmovmskpd, where the lanes
/// taken one by one are four extractions).
inline int lane_bits(const Mask4& mask) {
#if defined(__AVX__)
  return _mm256_movemask_pd(std::bit_cast<__m256d>(mask));
#else
  return (mask[0] < 0 ? 1 : 0) | (mask[1] < 0 ? 2 : 0) | (mask[2] < 0 ? 4 : 0) |
         (mask[3] < 0 ? 8 : 0);
#endif
}

/// True when any lane of the mask is.
inline bool any(const Mask4& mask) {
  return lane_bits(mask) != 0;
}
/// True when every lane of the mask is.
inline bool all(const Mask4& mask) {
  return lane_bits(mask) == 0xF;
}

/// `p`, with where it points hidden from the optimizer. GCC 12 materializes every vector
/// constant of four equal lanes with a broadcast instruction at each use (x86-64-v3 has no
/// broadcast memory operand); a constant read through a pointer it cannot see into stays a
/// memory operand of the arithmetic, one instruction fewer per use. The same values.
template <class T>
inline const T* opaque(const T* p) {
  asm("" : "+r"(p));
  return p;
}

inline constexpr std::uint64_t kSignBit = 0x8000'0000'0000'0000ull;

/// |x| per lane (clears the sign bit, as std::abs).
inline Real4 abs(const Real4& x) {
  return from_bits(bits(x) & ~kSignBit);
}

/// |magnitude| with the sign of `sign`, per lane (std::copysign).
inline Real4 copysign(const Real4& magnitude, const Real4& sign) {
  return from_bits((bits(magnitude) & ~kSignBit) | (bits(sign) & kSignBit));
}

/// a - b in lanes 0 and 2, a + b in lanes 1 and 3 (AVX: one vaddsubpd).
inline Real4 subtract_add(const Real4& a, const Real4& b) {
#if defined(__AVX__)
  return std::bit_cast<Real4>(
      _mm256_addsub_pd(std::bit_cast<__m256d>(a), std::bit_cast<__m256d>(b)));
#else
  return __builtin_shufflevector(a - b, a + b, 0, 5, 2, 7);
#endif
}

/// sgn per lane, as the scalar sgn of types.hpp: sgn(0) = 0, sgn(NaN) = 0.
inline Real4 sgn(const Real4& x) {
  const Real4 zero = broadcast(0.0);
  const Real4 one = broadcast(1.0);
  return select(x > zero, one, zero) - select(x < zero, one, zero);
}

/// sat per lane, as std::clamp(x, -1, 1) (NaN and -0 pass through).
inline Real4 sat(const Real4& x) {
  const Real4 one = broadcast(1.0);
  return select(x < -one, -one, select(one < x, one, x));
}

}  // namespace rovsmc::packet
