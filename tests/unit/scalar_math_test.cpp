#include "firmware/math/scalar_math.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace fc::math {
namespace {

// The float overloads must stay float: a silent promotion would put double-precision
// library calls on a single-precision FPU.
static_assert(std::is_same_v<decltype(sin(1.0f)), float>);
static_assert(std::is_same_v<decltype(atan2(1.0f, 2.0f)), float>);
static_assert(std::is_same_v<decltype(signed_pow_two_thirds(1.0f)), float>);
static_assert(std::is_same_v<decltype(atanh(0.5f)), float>);
static_assert(std::is_same_v<decltype(fma(1.0f, 2.0f, 3.0f)), float>);

TEST(ScalarMath, SignedPowersKeepSignAndMagnitude) {
  EXPECT_NEAR(signed_pow_two_thirds(-8.0), -4.0, 1e-12);
  EXPECT_NEAR(signed_pow_two_thirds(0.001f), 0.01f, 1e-7f);
  EXPECT_NEAR(signed_pow_half(-9.0), -3.0, 1e-12);
  EXPECT_EQ(signed_pow_half(0.0), 0.0);
  EXPECT_EQ(sign(0.0f), 0.0f);
}

TEST(ScalarMath, AtanhInvertsTanh) {
  for (double x : {-2.0, -0.3, 0.0, 0.7, 3.0}) EXPECT_NEAR(atanh(std::tanh(x)), x, 1e-12);
}

TEST(ScalarMath, FmaRoundsOnce) {
  // (1 + 2^-12)^2 - (1 + 2^-11) = 2^-24: lost by a rounded product in float, kept by fma.
  const float x = 1.0f + 1.0f / 4096.0f;
  EXPECT_EQ(fma(x, x, -(1.0f + 1.0f / 2048.0f)), 1.0f / 16777216.0f);
}

TEST(ScalarMath, WrapPiIsBoundedForLargeAngles) {
  EXPECT_NEAR(wrap_pi(3.0 * kPi<double> + 0.1), -kPi<double> + 0.1, 1e-12);
  EXPECT_NEAR(wrap_pi(-0.2f), -0.2f, 1e-7f);
  const float big = wrap_pi(1e6f);
  EXPECT_GE(big, -kPi<float>);
  EXPECT_LT(big, kPi<float>);
}

}  // namespace
}  // namespace fc::math
