// The Cortex-M4F images' float sin, cos and tan (firmware/math/float_trigonometry.hpp)
// against double over their whole domain: every float of [0, pi/4] sampled at a stride,
// then wider ranges up to the argument limit, both signs; the bounds are the header's
// (docs/derivation.md 22), not the measured values. Saturation beyond the limit, NaN for
// NaN and +-inf, the quarter-turn identities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "firmware/math/float_trigonometry.hpp"

namespace fc::math {
namespace {

struct Worst {
  double sin = 0.0, cos = 0.0, tan = 0.0;
};

/// About `samples` floats of [lo, hi] (evenly in their bit patterns), each with both signs.
Worst sweep(float lo, float hi, std::uint32_t samples) {
  std::uint32_t a = 0, b = 0;
  std::memcpy(&a, &lo, 4);
  std::memcpy(&b, &hi, 4);
  const std::uint32_t stride = std::max<std::uint32_t>(1U, (b - a) / samples);
  Worst w;
  for (std::uint32_t u = a; u <= b && u >= a; u += stride) {
    float x = 0.0F;
    std::memcpy(&x, &u, 4);
    for (const float v : {x, -x}) {
      const double xd = v;
      w.sin = std::max(w.sin, std::fabs(double(float_sin(v)) - std::sin(xd)));
      w.cos = std::max(w.cos, std::fabs(double(float_cos(v)) - std::cos(xd)));
      const double t = std::tan(xd);
      if (std::fabs(t) < 10.0) w.tan = std::max(w.tan, std::fabs(double(float_tan(v)) - t) / std::max(1.0, std::fabs(t)));
    }
  }
  return w;
}

TEST(FloatTrigonometry, WithinTheBoundUpTo8192Radians) {
  for (const auto& [lo, hi] : {std::pair{0.0F, 0.7853982F}, std::pair{0.7853982F, 6.2831855F},
                               std::pair{6.2831855F, 200.0F}, std::pair{200.0F, 8192.0F}}) {
    const Worst w = sweep(lo, hi, 400'000);
    EXPECT_LE(w.sin, 1e-7) << lo << ".." << hi;
    EXPECT_LE(w.cos, 1e-7) << lo << ".." << hi;
    EXPECT_LE(w.tan, 3e-7) << lo << ".." << hi;  // relative to max(1, |tan|), where |tan| < 10
  }
}

TEST(FloatTrigonometry, WithinTheWiderBoundUpToTheLimit) {
  const Worst w = sweep(8192.0F, kFloatTrigArgumentLimit, 400'000);
  EXPECT_LE(w.sin, 1.2e-6);
  EXPECT_LE(w.cos, 1.2e-6);
}

TEST(FloatTrigonometry, ExactWhereTheAnswerIs) {
  EXPECT_EQ(float_sin(0.0F), 0.0F);
  EXPECT_EQ(float_cos(0.0F), 1.0F);
  EXPECT_EQ(float_tan(0.0F), 0.0F);
  EXPECT_TRUE(std::signbit(float_sin(-0.0F)));
  // Odd and even: the sign of the argument moves only sin and tan.
  for (const float x : {0.3F, 1.7F, 4.0F, 100.25F}) {
    EXPECT_EQ(float_sin(-x), -float_sin(x));
    EXPECT_EQ(float_cos(-x), float_cos(x));
    EXPECT_EQ(float_tan(-x), -float_tan(x));
  }
}

TEST(FloatTrigonometry, BeyondTheLimitSaturatesNonFiniteIsNaN) {
  const float at_limit = float_sin(kFloatTrigArgumentLimit);
  EXPECT_EQ(float_sin(1e30F), at_limit);
  EXPECT_EQ(float_sin(-1e30F), -at_limit);
  EXPECT_EQ(float_cos(std::numeric_limits<float>::max()), float_cos(kFloatTrigArgumentLimit));
  EXPECT_LE(std::fabs(at_limit), 1.0F);
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()}) {
    EXPECT_TRUE(std::isnan(float_sin(bad)));
    EXPECT_TRUE(std::isnan(float_cos(bad)));
    EXPECT_TRUE(std::isnan(float_tan(bad)));
  }
}

}  // namespace
}  // namespace fc::math
