// The element-wise nonlinearities of the paper: sgn (with sgn(0) = 0), sig(x)^a = |x|^a sgn(x)
// and the boundary-layer saturation sat.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "rovsmc/fast_power.hpp"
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

// ---- Fast powers for exponents in sevenths (alpha = 9/7, 2 - alpha = 5/7, phi = 3/7) ---------

// Distance from `value` to the long-double reference, in units in the last place of the double
// nearest the reference (subnormal spacing below the normal range).
double ulp_distance(double value, long double reference) {
  int exponent = 0;
  std::frexp(static_cast<double>(reference), &exponent);
  const long double ulp =
      std::fabs(static_cast<double>(reference)) < std::numeric_limits<double>::min()
          ? std::ldexp(1.0L, -1074)
          : std::ldexp(1.0L, exponent - 53);
  return static_cast<double>(std::fabs(static_cast<long double>(value) - reference) / ulp);
}

bool long_double_is_extended() {
  return std::numeric_limits<long double>::digits >= 64;
}

TEST(ExponentInSevenths, RecognisesWholeSeventhsOnly) {
  EXPECT_EQ(exponent_in_sevenths(9.0 / 7.0), 9);
  EXPECT_EQ(exponent_in_sevenths(5.0 / 7.0), 5);
  EXPECT_EQ(exponent_in_sevenths(2.0 - 9.0 / 7.0), 0);  // not the double nearest 5/7
  EXPECT_EQ(exponent_in_sevenths(3.0 / 7.0), 3);
  EXPECT_EQ(exponent_in_sevenths(1.0 / 7.0), 1);
  EXPECT_EQ(exponent_in_sevenths(27.0 / 7.0), 27);
  // Whole numbers (multiples of 7) and other exponents go to std::pow.
  for (const double a : {1.0, 2.0, 3.0, 0.0, 0.5, 1.5, 4.0, 28.0 / 7.0, -9.0 / 7.0}) {
    EXPECT_EQ(exponent_in_sevenths(a), 0) << a;
  }
  EXPECT_EQ(exponent_in_sevenths(std::nextafter(9.0 / 7.0, 2.0)), 0);
  EXPECT_EQ(exponent_in_sevenths(std::nextafter(9.0 / 7.0, 0.0)), 0);
}

TEST(SeventhRoot, SpecialValues) {
  EXPECT_EQ(seventh_root(0.0), 0.0);
  EXPECT_EQ(seventh_root(1.0), 1.0);
  EXPECT_EQ(seventh_root(128.0), 2.0);
  EXPECT_EQ(seventh_root(std::ldexp(1.0, -70)), std::ldexp(1.0, -10));
  EXPECT_EQ(seventh_root(std::ldexp(1.0, -1071)), std::ldexp(1.0, -153));  // subnormal
  EXPECT_EQ(seventh_root(std::ldexp(1.0, 1015)), std::ldexp(1.0, 145));
  EXPECT_EQ(seventh_root(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(seventh_root(std::numeric_limits<double>::quiet_NaN())));
}

// A random positive finite double: random bits, one in eight forced subnormal.
double random_positive_double(std::mt19937_64& rng) {
  for (;;) {
    std::uint64_t bits = rng() & 0x7FFF'FFFF'FFFF'FFFFull;
    if (bits % 8 == 0) bits &= 0x000F'FFFF'FFFF'FFFFull;  // exponent field 0
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x) && x > 0.0) return x;
  }
}

TEST(SeventhRoot, WithinTwoUlpOverEveryPositiveDouble) {
  if (!long_double_is_extended()) GTEST_SKIP() << "needs an extended long double reference";
  std::mt19937_64 rng(77);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = random_positive_double(rng);
    // 1/7 in long double: its rounding moves x^(1/7) by < 1e-19 relative, far below 1 ulp.
    const long double reference = std::pow(static_cast<long double>(x), 1.0L / 7.0L);
    worst = std::max(worst, ulp_distance(seventh_root(x), reference));
  }
  EXPECT_LE(worst, 2.0);
}

double worst_power_ulp(int n, std::mt19937_64& rng, double min_decade, double max_decade) {
  std::uniform_real_distribution<double> decade(min_decade, max_decade);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double x = std::pow(10.0, decade(rng));
    const long double reference =
        std::pow(static_cast<long double>(x), static_cast<long double>(n) / 7.0L);
    worst = std::max(worst, ulp_distance(power_in_sevenths(x, seventh_root(x), n), reference));
  }
  return worst;
}

// |x|^(n/7) for every n < 28 not a multiple of 7, over |x| in [1e-30, 1e30]: every velocity
// error and sliding variable of a closed loop that has not diverged (|state| < 1e6).
TEST(PowerInSevenths, WithinAFewUlpOnTheClosedLoopRange) {
  if (!long_double_is_extended()) GTEST_SKIP() << "needs an extended long double reference";
  std::mt19937_64 rng(78);
  for (int n = 1; n < 28; ++n) {
    if (n % 7 == 0) continue;
    EXPECT_LE(worst_power_ulp(n, rng, -30.0, 30.0), 8.0) << "n = " << n;
  }
}

// types.hpp documents power_in_sevenths as "within a few ulp of the exact power" with only 0,
// inf and NaN excepted: so for every finite |x| whose exact power is a normal double. The
// intermediate |x|^q or |x|^(q+1) can overflow or underflow where the power itself does not
// (for example n = 27, |x| = 1e78 gives inf for 7.2e300; n = 13, |x| = 1e-160 loses 5 digits).
TEST(PowerInSevenths, WithinAFewUlpWheneverTheExactPowerIsNormal) {
  if (!long_double_is_extended()) GTEST_SKIP() << "needs an extended long double reference";
  std::mt19937_64 rng(80);
  for (int n = 1; n < 28; ++n) {
    if (n % 7 == 0) continue;
    double worst = 0.0;
    double worst_x = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const double x = random_positive_double(rng);
      const long double reference =
          std::pow(static_cast<long double>(x), static_cast<long double>(n) / 7.0L);
      if (!(reference >= std::numeric_limits<double>::min() &&
            reference <= std::numeric_limits<double>::max())) {
        continue;
      }
      const double distance = ulp_distance(power_in_sevenths(x, seventh_root(x), n), reference);
      if (distance > worst) {
        worst = distance;
        worst_x = x;
      }
    }
    EXPECT_LE(worst, 8.0) << "n = " << n << ", worst at |x| = " << worst_x;
  }
}

TEST(SigSevenths, MatchesSigAndIsOdd) {
  std::mt19937 rng(79);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (const int n : {3, 5, 9}) {  // phi, 2 - alpha, alpha of Table II
    const double a = n / 7.0;
    EXPECT_EQ(sig_sevenths(0.0, seventh_root(0.0), n), 0.0);
    EXPECT_EQ(sig_sevenths(-0.0, seventh_root(0.0), n), 0.0);
    for (int k = 0; k < 2000; ++k) {
      const double x = value(rng);
      const double fast = sig_sevenths(x, seventh_root(std::abs(x)), n);
      EXPECT_NEAR(fast, sig(x, a), 2e-15 * std::abs(sig(x, a))) << "x = " << x << ", n = " << n;
      EXPECT_EQ(sig_sevenths(-x, seventh_root(std::abs(x)), n), -fast);
    }
  }
}

}  // namespace
}  // namespace rovsmc
