// FilteredDifferentiator (docs/derivation.md section 12): backward difference through a
// first-order low-pass, H(z) = (1/(tau + dt)) (1 - z^-1) / (1 - p z^-1), p = tau/(tau + dt).
// Mutations of every step fail at least one test (table in ppc_position_law_test.cpp).
#include "firmware/estimation/filtered_differentiator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <complex>
#include <limits>
#include <numbers>

namespace fc {
namespace {

template <typename T>
constexpr bool kIsFloat = std::is_same_v<T, float>;

constexpr double kTau = 0.005;
constexpr double kDt = 0.001;

template <typename T>
class FilteredDifferentiatorTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FilteredDifferentiatorTest, Scalars);

template <typename T>
FilteredDifferentiator<T> make_differentiator() {
  FilteredDifferentiator<T> d;
  d.configure({T(kTau)});
  return d;
}

TYPED_TEST(FilteredDifferentiatorTest, FirstSampleOnlyStoresTheValue) {
  using T = TypeParam;
  FilteredDifferentiator<T> d = make_differentiator<T>();
  const Vec3<T> x0(T(5), T(-7), T(100));
  EXPECT_EQ(d.update(x0, T(kDt)), Vec3<T>::Zero());  // a large offset is not a derivative
  // Second sample: one step of the filter from 0 towards the backward difference.
  const Vec3<T> x1 = x0 + Vec3<T>(T(0.001), T(0.002), T(-0.003));
  const Vec3<T> out = d.update(x1, T(kDt));
  const double a = kDt / (kTau + kDt);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(double(out[i]), a * (double(x1[i]) - double(x0[i])) / kDt, kIsFloat<T> ? 2e-2 : 1e-9);
  }
  // After reset the next sample is a first sample again.
  d.reset();
  EXPECT_EQ(d.update(x1 * T(3), T(kDt)), Vec3<T>::Zero());
}

// A ramp of slope s gives d_k = s (1 - p^k) after k differences: exact, then s.
TYPED_TEST(FilteredDifferentiatorTest, RampSlopeIsRecoveredAfterTheTransient) {
  using T = TypeParam;
  FilteredDifferentiator<T> d = make_differentiator<T>();
  const Vec3<T> slope(T(0.5), T(-2), T(3));
  const double p = kTau / (kTau + kDt);
  for (int k = 0; k <= 200; ++k) {
    const Vec3<T> out = d.update(slope * T(k * kDt), T(kDt));
    for (int i = 0; i < 3; ++i) {
      const double expected = double(slope[i]) * (1.0 - std::pow(p, k));
      ASSERT_NEAR(double(out[i]), expected, kIsFloat<T> ? 1e-3 : 1e-9) << "k " << k;
    }
  }
  EXPECT_NEAR(double(d.derivative()[1]), -2.0, kIsFloat<T> ? 1e-3 : 1e-12);
}

// Steady state under x_k = sin(w k dt): |H| sin(w k dt + arg H) with H at z = exp(j w dt).
TYPED_TEST(FilteredDifferentiatorTest, SinusoidFollowsTheDocumentedTransferFunction) {
  using T = TypeParam;
  for (double w : {6.0, 60.0, 200.0}) {
    FilteredDifferentiator<T> d = make_differentiator<T>();
    const std::complex<double> z_inv = std::exp(std::complex<double>(0.0, -w * kDt));
    const std::complex<double> h = (1.0 / (kTau + kDt)) * (1.0 - z_inv) / (1.0 - kTau / (kTau + kDt) * z_inv);
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double phase = w * k * kDt;
      const T x = T(std::sin(phase));
      const Vec3<T> out = d.update(Vec3<T>(x, -x, T(2) * x), T(kDt));
      if (k < 300) continue;  // p^300 = 1e-24 of the start-up left
      const double expected = std::abs(h) * std::sin(phase + std::arg(h));
      worst = std::max({worst, std::abs(double(out[0]) - expected), std::abs(double(out[1]) + expected),
                        std::abs(double(out[2]) - 2 * expected)});
    }
    EXPECT_LT(worst, (kIsFloat<T> ? 2e-4 : 1e-9) * w) << "w " << w;
    if (w == 6.0) {
      // At the attitude crossover: gain w, lag behind the true derivative atan(w tau) + w dt/2.
      EXPECT_NEAR(std::abs(h), w, 1e-2 * w);
      EXPECT_NEAR(std::numbers::pi / 2 - std::arg(h), std::atan(w * kTau) + w * kDt / 2, 1e-4);
    }
  }
}

TYPED_TEST(FilteredDifferentiatorTest, NonFiniteSampleIsRejectedAndTheDerivativeHeld) {
  using T = TypeParam;
  FilteredDifferentiator<T> d = make_differentiator<T>();
  for (int k = 0; k < 50; ++k) d.update(Vec3<T>::Constant(T(k) * T(kDt)), T(kDt));
  const Vec3<T> held = d.derivative();
  Vec3<T> bad = Vec3<T>::Constant(T(0.05));
  bad[1] = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(d.update(bad, T(kDt)), held);
  bad[1] = std::numeric_limits<T>::infinity();
  EXPECT_EQ(d.update(bad, T(kDt)), held);
  EXPECT_EQ(d.update(Vec3<T>::Constant(T(0.05)), T(0)), held);  // no time step
  EXPECT_EQ(d.rejected_input_count(), 3U);
  // The next good sample differences against the last good one (x = 49 dt): the ramp goes on.
  const Vec3<T> next = d.update(Vec3<T>::Constant(T(50) * T(kDt)), T(kDt));
  EXPECT_TRUE(next.allFinite());
  EXPECT_GT(double(next[0]), double(held[0]));
  EXPECT_LT(double(next[0]), 1.0 + 1e-5);
}

}  // namespace
}  // namespace fc
