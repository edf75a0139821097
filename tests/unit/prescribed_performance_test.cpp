#include "firmware/control/prescribed_performance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fc {
namespace {

const PerformanceEnvelopeAxis<double> kEnvelope{3.5, 0.01, 0.6};

TEST(PrescribedPerformance, EnvelopeDecaysFromRho0ToRhoInf) {
  EXPECT_DOUBLE_EQ(kEnvelope.rho_m(0.0), 3.5);
  EXPECT_NEAR(kEnvelope.rho_m(100.0), 0.01, 1e-12);
  const double h = 1e-6;
  EXPECT_NEAR(kEnvelope.rho_dot_m_s(1.3), (kEnvelope.rho_m(1.3 + h) - kEnvelope.rho_m(1.3 - h)) / (2 * h), 1e-8);
  EXPECT_NEAR(kEnvelope.rho_ddot_m_s2(1.3),
              (kEnvelope.rho_dot_m_s(1.3 + h) - kEnvelope.rho_dot_m_s(1.3 - h)) / (2 * h), 1e-8);
}

// The transform evaluates exp(-h t) once and shares it between rho, rho_dot and rho_ddot
// (fewer exp calls for the fixed-point build). For float and double that must be the very
// same arithmetic as the envelope's own formulas, Eq. (21) and its derivatives, with their
// own exp each: the paper's runs stay reproducible bit for bit.
template <typename T>
void expect_shared_decay_bit_identical() {
  const PerformanceEnvelopeAxis<T> env{T(3.5), T(0.01), T(0.6)};
  for (int k = 0; k <= 30000; k += 7) {
    const T t = static_cast<T>(k) / T(1000);
    const T rho = (env.rho_0_m - env.rho_inf_m) * std::exp(-env.decay_rate_1_s * t) + env.rho_inf_m;
    const T rho_dot = -env.decay_rate_1_s * (env.rho_0_m - env.rho_inf_m) * std::exp(-env.decay_rate_1_s * t);
    const T rho_ddot =
        env.decay_rate_1_s * env.decay_rate_1_s * (env.rho_0_m - env.rho_inf_m) * std::exp(-env.decay_rate_1_s * t);
    ASSERT_EQ(env.rho_m(t), rho) << t;
    ASSERT_EQ(env.rho_dot_m_s(t), rho_dot) << t;
    ASSERT_EQ(env.rho_ddot_m_s2(t), rho_ddot) << t;
    const auto s = prescribed_performance_transform(env, t, T(0.3) * rho, T(0.1));
    ASSERT_EQ(s.rho_m, rho) << t;
    ASSERT_EQ(s.v, rho_dot / rho) << t;
    ASSERT_EQ(s.v_dot, rho_ddot / rho - s.v * s.v) << t;
  }
}

TEST(PrescribedPerformance, SharedDecayGivesTheEnvelopeFormulasBitForBit) {
  expect_shared_decay_bit_identical<double>();
  expect_shared_decay_bit_identical<float>();
}

TEST(PrescribedPerformance, EpsilonIsZeroIfAndOnlyIfErrorIsZero) {
  for (double t : {0.0, 1.0, 5.0, 20.0}) {
    const double rho = kEnvelope.rho_m(t);
    EXPECT_EQ(prescribed_performance_transform(kEnvelope, t, 0.0, 0.3).epsilon, 0.0);
    for (double fraction : {-0.99, -0.5, -1e-6, 1e-6, 0.5, 0.99}) {
      const auto s = prescribed_performance_transform(kEnvelope, t, fraction * rho, 0.0);
      EXPECT_NE(s.epsilon, 0.0);
      EXPECT_EQ(std::signbit(s.epsilon), std::signbit(fraction));  // same sign as e
      EXPECT_FALSE(s.clamped);
    }
  }
}

// Along a smooth error trajectory, eps_dot and r_dot must be the time derivatives of
// eps and r (central differences), and v_dot that of v.
TEST(PrescribedPerformance, DerivativesMatchFiniteDifferences) {
  auto e = [](double t) { return 0.8 * std::cos(1.7 * t) * std::exp(-0.5 * t); };
  auto e_dot = [](double t) {
    return std::exp(-0.5 * t) * (-0.8 * 1.7 * std::sin(1.7 * t) - 0.4 * std::cos(1.7 * t));
  };
  const double h = 1e-6;
  for (double t : {0.1, 0.7, 1.9, 3.3}) {
    const auto s = prescribed_performance_transform(kEnvelope, t, e(t), e_dot(t));
    const auto plus = prescribed_performance_transform(kEnvelope, t + h, e(t + h), e_dot(t + h));
    const auto minus = prescribed_performance_transform(kEnvelope, t - h, e(t - h), e_dot(t - h));
    ASSERT_FALSE(s.clamped);
    EXPECT_NEAR(s.epsilon_dot, (plus.epsilon - minus.epsilon) / (2 * h), 1e-6 * (1 + std::abs(s.epsilon_dot)));
    EXPECT_NEAR(s.r_dot, (plus.r - minus.r) / (2 * h), 1e-6 * (1 + std::abs(s.r_dot)));
    EXPECT_NEAR(s.v_dot, (plus.v - minus.v) / (2 * h), 1e-6);
  }
}

TEST(PrescribedPerformance, NeverProducesNaNAtOrBeyondTheEnvelope) {
  for (double fraction : {0.999, 1.0, 1.5, -3.0, 1e9}) {
    const double rho = kEnvelope.rho_m(2.0);
    const auto s = prescribed_performance_transform(kEnvelope, 2.0, fraction * rho, 5.0);
    EXPECT_TRUE(s.clamped);
    EXPECT_TRUE(std::isfinite(s.epsilon) && std::isfinite(s.epsilon_dot) && std::isfinite(s.r) &&
                std::isfinite(s.r_dot));
    EXPECT_LT(std::abs(s.lambda), 1.0);
    EXPECT_EQ(s.epsilon_dot, 0.0);  // lambda held: its rate is zero by definition
  }
  const auto nan_case = prescribed_performance_transform(kEnvelope, 2.0, std::nan(""), 0.0);
  EXPECT_TRUE(nan_case.clamped);
  EXPECT_TRUE(std::isfinite(nan_case.epsilon));
}

TEST(PrescribedPerformance, FloatTransformAgreesWithDouble) {
  const PerformanceEnvelopeAxis<float> env_f{3.5f, 0.01f, 0.6f};
  for (double t : {0.0, 4.0, 12.0}) {
    const double e = 0.6 * kEnvelope.rho_m(t);
    const auto d = prescribed_performance_transform(kEnvelope, t, e, 0.01);
    const auto f = prescribed_performance_transform(env_f, float(t), float(e), 0.01f);
    EXPECT_NEAR(double(f.epsilon), d.epsilon, 1e-5);
    EXPECT_NEAR(double(f.r), d.r, 1e-5 * d.r);
  }
}

}  // namespace
}  // namespace fc
