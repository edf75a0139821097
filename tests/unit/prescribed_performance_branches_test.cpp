// The prescribed-performance envelope and transform in every scalar the core is instantiated
// for (float, double and fc::Q32, which the fixed-point core flies): valid() refuses each of
// its three conditions alone (rho_0 > rho_inf > 0, h > 0), and an error beyond the envelope on
// either side is clamped to +-kLambdaMax with its sign, with a zero rate bracket and
// r_dot = -r v (the header's "while clamped lambda does not move").
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/prescribed_performance.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;

template <typename T>
class PrescribedPerformanceBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(PrescribedPerformanceBranches, Scalars);

TYPED_TEST(PrescribedPerformanceBranches, ValidRefusesEachConditionAlone) {
  using T = TypeParam;
  const PerformanceEnvelopeAxis<T> good{T(0.5), T(0.01), T(1)};
  EXPECT_TRUE(good.valid());
  PerformanceEnvelopeAxis<T> e = good;
  e.rho_0_m = T(0.01);  // not above rho_inf
  EXPECT_FALSE(e.valid());
  e = good;
  e.rho_inf_m = T(0);
  EXPECT_FALSE(e.valid());
  e.rho_inf_m = T(-0.01);
  EXPECT_FALSE(e.valid());
  e = good;
  e.decay_rate_1_s = T(0);
  EXPECT_FALSE(e.valid());
}

TYPED_TEST(PrescribedPerformanceBranches, AnErrorBeyondTheEnvelopeIsClampedWithItsSign) {
  using T = TypeParam;
  const PerformanceEnvelopeAxis<T> env{T(0.5), T(0.01), T(1)};
  const double lambda_max = as_double(kLambdaMax<T>);
  for (const int sign : {-1, 1}) {
    // At t = 0, rho = 0.5: an error of 1 m is lambda = 2, outside.
    const PrescribedPerformanceState<T> s =
        prescribed_performance_transform(env, T(0), sign > 0 ? T(1) : T(-1), T(3));
    EXPECT_TRUE(s.clamped) << sign;
    EXPECT_NEAR(as_double(s.lambda), sign * lambda_max, 1e-9) << sign;
    EXPECT_NEAR(as_double(s.epsilon), sign * std::atanh(0.999), 1e-4) << sign;
    EXPECT_EQ(s.e_dot_minus_e_v, T(0)) << sign;
    EXPECT_EQ(s.epsilon_dot, T(0)) << sign;
    EXPECT_EQ(s.r_dot, T(0) - s.r * s.v) << sign;
    // r = 1 / ((1 - lambda_max^2) rho); 1 - lambda^2 cancels to float's 3e-5 relative.
    const double r = 1.0 / ((1.0 - lambda_max * lambda_max) * 0.5);
    EXPECT_NEAR(as_double(s.r), r, 1e-4 * r) << sign;
  }
  // Inside: lambda = e / rho, not clamped, bracket e_dot - e v with v = -h (rho_0 - rho_inf) / rho.
  const PrescribedPerformanceState<T> in = prescribed_performance_transform(env, T(0), T(0.25), T(0.1));
  EXPECT_FALSE(in.clamped);
  EXPECT_NEAR(as_double(in.lambda), 0.5, 1e-6);
  const double v = -0.49 / 0.5;
  EXPECT_NEAR(as_double(in.e_dot_minus_e_v), 0.1 - 0.25 * v, 1e-6);
}

}  // namespace
}  // namespace fc
