// The element-wise nonlinearities of the paper: sgn (with sgn(0) = 0), sig(x)^a = |x|^a sgn(x)
// and the boundary-layer saturation sat.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rovsmc/types.hpp"

namespace rovsmc {
namespace {

TEST(Sgn, ZeroIsZero) {
  EXPECT_EQ(sgn(0.0), 0.0);
  EXPECT_EQ(sgn(-0.0), 0.0);
}

TEST(Sgn, SignOfNonzeroValues) {
  for (const double x : {1e-300, std::numeric_limits<double>::denorm_min(), 0.5, 1.0, 3.0, 1e300,
                         std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(sgn(x), 1.0) << x;
    EXPECT_EQ(sgn(-x), -1.0) << -x;
  }
}

TEST(Sgn, VectorIsElementWise) {
  const Vec4 x(-2.0, 0.0, 1e-12, -0.0);
  EXPECT_EQ(sgn(x), Vec4(-1.0, 0.0, 1.0, 0.0));
}

TEST(Sig, ZeroForEveryExponent) {
  // Including 0 < a < 1, where |x|^a has an infinite slope at 0, and a = 0.
  for (const double a : {0.0, 1e-3, 3.0 / 7.0, 0.5, 5.0 / 7.0, 1.0, 9.0 / 7.0, 2.0, 3.5}) {
    EXPECT_EQ(sig(0.0, a), 0.0) << "a = " << a;
    EXPECT_EQ(sig(-0.0, a), 0.0) << "a = " << a;
    EXPECT_TRUE(std::isfinite(sig(1e-300, a))) << "a = " << a;
  }
}

TEST(Sig, OddSymmetry) {
  std::mt19937 rng(20240501);
  std::uniform_real_distribution<double> value(1e-6, 10.0);
  std::uniform_real_distribution<double> exponent(0.05, 2.5);
  for (int k = 0; k < 1000; ++k) {
    const double x = value(rng);
    const double a = exponent(rng);
    EXPECT_EQ(sig(-x, a), -sig(x, a)) << "x = " << x << ", a = " << a;
    EXPECT_GT(sig(x, a), 0.0);
  }
}

TEST(Sig, ExponentOneReturnsTheArgumentExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-100.0, 100.0);
  for (int k = 0; k < 1000; ++k) {
    const double x = value(rng);
    EXPECT_EQ(sig(x, 1.0), x);
  }
  for (const double x : {0.1, 1.0 / 3.0, -2.0 / 3.0, 1e-310, -1e300}) {
    EXPECT_EQ(sig(x, 1.0), x);
  }
}

TEST(Sig, MatchesPowerTimesSign) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-5.0, 5.0);
  std::uniform_real_distribution<double> exponent(0.05, 2.5);
  for (int k = 0; k < 1000; ++k) {
    const double x = value(rng);
    const double a = exponent(rng);
    const double sign = x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
    const double expected = std::pow(std::abs(x), a) * sign;
    EXPECT_NEAR(sig(x, a), expected, 1e-15 * std::abs(expected)) << "x = " << x << ", a = " << a;
  }
  // A few values by hand.
  EXPECT_NEAR(sig(-4.0, 0.5), -2.0, 1e-15);
  EXPECT_NEAR(sig(8.0, 1.0 / 3.0), 2.0, 1e-15);
  EXPECT_NEAR(sig(-3.0, 2.0), -9.0, 1e-14);
}

TEST(Sig, VectorUsesItsOwnExponentPerElement) {
  const Vec4 x(-4.0, 9.0, 0.0, -0.3);
  const Vec4 a(0.5, 0.5, 3.0 / 7.0, 1.0);
  const Vec4 out = sig(x, a);
  EXPECT_NEAR(out[0], -2.0, 1e-15);
  EXPECT_NEAR(out[1], 3.0, 1e-15);
  EXPECT_EQ(out[2], 0.0);
  EXPECT_EQ(out[3], -0.3);
}

TEST(Sat, ClampsToUnitInterval) {
  EXPECT_EQ(sat(0.0), 0.0);
  EXPECT_EQ(sat(0.3), 0.3);
  EXPECT_EQ(sat(-0.999), -0.999);
  EXPECT_EQ(sat(1.0), 1.0);
  EXPECT_EQ(sat(-1.0), -1.0);
  EXPECT_EQ(sat(1.0000001), 1.0);
  EXPECT_EQ(sat(-25.0), -1.0);
  EXPECT_EQ(sat(1e300), 1.0);
  EXPECT_EQ(sat(-std::numeric_limits<double>::infinity()), -1.0);
}

}  // namespace
}  // namespace rovsmc
