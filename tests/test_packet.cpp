// The four-lane operations of packet.hpp and the packet overloads of types.hpp are the scalar
// ones lane by lane, bit for bit, including at 0, -0, subnormals, infinities and NaN: the
// control law and the observer use them in place of the scalar functions.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "rovsmc/fast_power.hpp"
#include "rovsmc/packet.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The same bits, or both NaN (the payload of a NaN is not part of any contract).
bool same(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Special values, then random doubles of every magnitude and sign (one in eight subnormal).
std::vector<double> test_values() {
  std::vector<double> v = {0.0,
                           -0.0,
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           1e-310,
                           0.5,
                           -1.0,
                           1.0,
                           -1.0000000000000002,
                           1.0000000000000002,
                           128.0,
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           kInf,
                           -kInf,
                           kNaN};
  std::mt19937_64 rng(91);
  for (int k = 0; k < 40000; ++k) {
    std::uint64_t bits = rng();
    if (bits % 8 == 0) bits &= 0x800F'FFFF'FFFF'FFFFull;  // exponent field 0: subnormal
    v.push_back(std::bit_cast<double>(bits));
  }
  std::uniform_real_distribution<double> closed_loop(-1.0, 1.0);  // errors and surfaces
  for (int k = 0; k < 20000; ++k) v.push_back(closed_loop(rng));
  return v;
}

// Calls f(x) for every window of four consecutive test values, so that each value meets each
// lane.
template <class F>
void for_each_packet(const std::vector<double>& v, F&& f) {
  for (std::size_t start = 0; start + 4 <= v.size(); ++start) {
    const packet::Real4 x = {v[start], v[start + 1], v[start + 2], v[start + 3]};
    f(x);
  }
}

TEST(Packet, LoadAndStoreKeepTheLanesInVec4Order) {
  const Vec4 v(1.0, -2.0, 3.5, -0.0);
  const packet::Real4 p = packet::load(v);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], -2.0);
  EXPECT_EQ(p[2], 3.5);
  EXPECT_TRUE(std::signbit(p[3]));
  EXPECT_EQ(packet::to_vec4(p), v);
}

TEST(Packet, SgnSatAbsAndCopysignAreTheScalarOnes) {
  const std::vector<double> v = test_values();
  for_each_packet(v, [](const packet::Real4& x) {
    const packet::Real4 sign = packet::sgn(x);
    const packet::Real4 saturated = packet::sat(x);
    const packet::Real4 magnitude = packet::abs(x);
    const packet::Real4 flipped = packet::copysign(x, -x);
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(same(sign[i], sgn(x[i]))) << x[i];
      EXPECT_TRUE(same(saturated[i], sat(x[i]))) << x[i];
      EXPECT_TRUE(same(magnitude[i], std::abs(x[i]))) << x[i];
      EXPECT_TRUE(same(flipped[i], std::copysign(x[i], -x[i]))) << x[i];
    }
  });
}

TEST(Packet, SelectAndAnyFollowTheMask) {
  const packet::Real4 a = {1.0, 2.0, 3.0, 4.0};
  const packet::Real4 b = {-1.0, -2.0, -3.0, -4.0};
  const packet::Mask4 mask = a > packet::Real4{0.0, 5.0, 0.0, 5.0};
  const packet::Real4 chosen = packet::select(mask, a, b);
  EXPECT_EQ(chosen[0], 1.0);
  EXPECT_EQ(chosen[1], -2.0);
  EXPECT_EQ(chosen[2], 3.0);
  EXPECT_EQ(chosen[3], -4.0);
  EXPECT_TRUE(packet::any(mask));
  EXPECT_FALSE(packet::any(a > packet::broadcast(10.0)));
  EXPECT_TRUE(packet::any(a > packet::Real4{9.0, 9.0, 9.0, 3.5}));  // the last lane alone
}

TEST(Packet, SeventhRootIsTheScalarOneBitForBit) {
  std::vector<double> v = test_values();
  for (double& x : v) x = std::abs(x);  // the contract: x >= 0
  for_each_packet(v, [](const packet::Real4& x) {
    const packet::Real4 root = seventh_root(x);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(same(root[i], seventh_root(x[i]))) << x[i];
  });
}

TEST(Packet, SigSeventhsIsTheScalarOneBitForBit) {
  const std::vector<double> v = test_values();
  for (const int n : {3, 5, 9, 1, 2, 4, 6, 8, 10, 11, 12, 13, 16, 27, 7, 14}) {
    for_each_packet(v, [n](const packet::Real4& x) {
      const packet::Real4 root = seventh_root(packet::abs(x));
      const packet::Real4 power = sig_sevenths(x, root, n);
      for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(same(power[i], sig_sevenths(x[i], seventh_root(std::abs(x[i])), n)))
            << "x = " << x[i] << ", n = " << n;
      }
    });
  }
}

TEST(Packet, VectorSgnIsElementWise) {
  const Vec4 x(-2.0, kNaN, 1e-320, -0.0);
  const Vec4 s = sgn(x);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(same(s[i], sgn(x[i]))) << i;
}

}  // namespace
}  // namespace rovsmc
