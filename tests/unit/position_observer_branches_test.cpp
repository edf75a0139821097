// The position observers' refusals and their gap bridge in every scalar the core is
// instantiated for (float, double and fc::Q32, which the fixed-point core flies):
// - ExtendedStateObserver and HarmonicDisturbanceObserver: each configure refusal (term by
//   term, every channel) keeps the previous configuration; a first sample that is not finite
//   does not start the observer and is counted; a gap as the very first step re-anchors
//   without an Euler step.
// - HDO: set_feedforward_lead refuses a lead outside [0, 0.25 s] on any axis and keeps the
//   old one; a gap propagates the harmonic pair by the rotation w x elapsed (Assumption 1's
//   model run exactly), amplitude kept.
// - FilteredDifferentiator: a ramp's slope is reached, a bad sample or dt counted and the
//   derivative held.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/extended_state_observer.hpp"
#include "firmware/estimation/filtered_differentiator.hpp"
#include "firmware/estimation/harmonic_disturbance_observer.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;
using scalar_test::from_double;
using scalar_test::not_finite;
using scalar_test::not_non_negative;

template <typename T>
class PositionObserverBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(PositionObserverBranches, Scalars);

TYPED_TEST(PositionObserverBranches, EsoRefusesEachBadTermAndKeepsItsConfiguration) {
  using T = TypeParam;
  using Eso = ExtendedStateObserver<T>;
  using R = typename Eso::ConfigureResult;
  using P = typename Eso::Params;
  Eso eso;
  P good;
  good.max_step_s = T(0.02);
  ASSERT_EQ(eso.configure(good), R::kOk);
  auto refused = [&](auto spoil, R expected, const char* what) {
    P p = good;
    spoil(p);
    EXPECT_EQ(eso.configure(p), expected) << what;
  };
  refused([](P& p) { p.mass_kg = T(0); }, R::kNonPositiveMass, "mass 0");
  refused([](P& p) { p.mass_kg = not_non_negative<T>(); }, R::kNonPositiveMass, "mass not finite");
  for (int i = 0; i < 3; ++i) {
    refused([i](P& p) { p.l1[i] = T(0); }, R::kNonPositiveGain, "l1");
    refused([i](P& p) { p.l2[i] = T(-1); }, R::kNonPositiveGain, "l2");
    refused([i](P& p) { p.l2[i] = not_non_negative<T>(); }, R::kNonPositiveGain, "l2 not finite");
  }
  refused([](P& p) { p.max_step_s = T(-1); }, R::kInvalidMaxStep, "max step");
  refused([](P& p) { p.max_velocity_error_jump_m_s = T(-1); }, R::kInvalidJumpGate, "jump");
  refused([](P& p) { p.max_velocity_error_jump_m_s = T(1); }, R::kInvalidJumpGate, "jump without rate");
  // Still the first configuration: a 30 ms interval is a gap (max step 20 ms).
  PositionObserverInput<T> in;
  eso.update(in, T(0.005));
  eso.update(in, T(0.03));
  EXPECT_EQ(eso.gap_count(), 1U);
}

TYPED_TEST(PositionObserverBranches, EsoIsNotStartedByANonFiniteFirstSampleAndAFirstGapOnlyReanchors) {
  using T = TypeParam;
  ExtendedStateObserver<T> eso;
  typename ExtendedStateObserver<T>::Params p;
  p.max_step_s = T(0.01);
  ASSERT_EQ(eso.configure(p), ExtendedStateObserver<T>::ConfigureResult::kOk);
  PositionObserverInput<T> bad;
  bad.velocity_error_m_s.x() = not_finite<T>();
  eso.update(bad, T(0.005));
  EXPECT_FALSE(eso.initialized());
  EXPECT_EQ(eso.rejected_input_count(), 1U);
  bad = {};
  bad.known_acceleration_m_s2.z() = not_finite<T>();
  eso.update(bad, T(0.005));
  EXPECT_FALSE(eso.initialized());
  EXPECT_EQ(eso.rejected_input_count(), 2U);
  // The first good sample starts it and is its anchor: the 10 ms of rejects before the start
  // are not carried, its 5 ms are an ordinary step.
  PositionObserverInput<T> good;
  good.velocity_error_m_s = Vec3<T>(T(0.1), T(0), T(0));
  good.known_acceleration_m_s2 = Vec3<T>(T(1), T(0), T(0));
  eso.update(good, T(0.005));
  EXPECT_TRUE(eso.initialized());
  EXPECT_EQ(eso.gap_count(), 0U);
  // A first sample whose interval is already a gap (15 ms > 10 ms): re-anchored on the sample,
  // no Euler step (there is no ordinary step length yet), so no disturbance.
  ExtendedStateObserver<T> late;
  ASSERT_EQ(late.configure(p), ExtendedStateObserver<T>::ConfigureResult::kOk);
  late.update(good, T(0.015));
  EXPECT_TRUE(late.initialized());
  EXPECT_EQ(late.gap_count(), 1U);
  EXPECT_EQ(late.disturbance_acceleration_m_s2().norm(), T(0));
}

TYPED_TEST(PositionObserverBranches, EsoGapAfterOrdinaryStepsKeepsTheConstantDisturbanceEstimate) {
  using T = TypeParam;
  ExtendedStateObserver<T> eso;
  typename ExtendedStateObserver<T>::Params p;
  p.max_step_s = T(0.02);
  ASSERT_EQ(eso.configure(p), ExtendedStateObserver<T>::ConfigureResult::kOk);
  // e_dot constant while the known input says -1 m/s^2 on x: the disturbance is +1 m/s^2.
  PositionObserverInput<T> in;
  in.known_acceleration_m_s2.x() = T(-1);
  for (int n = 0; n < 400; ++n) eso.update(in, T(0.005));
  const T before = eso.disturbance_acceleration_m_s2().x();
  EXPECT_NEAR(as_double(before), 1.0, 1e-3);
  // 100 ms without a sample: the constant model's exact propagation is "unchanged"; the
  // re-anchor makes the closing step's innovation zero, so z2 does not move.
  eso.update(in, T(0.1));
  EXPECT_EQ(eso.gap_count(), 1U);
  EXPECT_EQ(eso.disturbance_acceleration_m_s2().x(), before);
}

template <typename T>
typename HarmonicDisturbanceObserver<T>::Params hdo_params() {
  typename HarmonicDisturbanceObserver<T>::Params p;
  p.disturbance_frequency_rad_s = Vec3<T>(T(0.94), T(0.94), T(0.94));
  p.max_step_s = T(0.02);
  return p;
}

TYPED_TEST(PositionObserverBranches, HdoConstantModeGainsPlaceTheQuadruplePole) {
  using T = TypeParam;
  HarmonicDisturbanceObserver<T> hdo;
  typename HarmonicDisturbanceObserver<T>::Params p = hdo_params<T>();
  p.constant_mode = true;
  p.pole_rad_s = T(5);
  p.disturbance_frequency_rad_s = Vec3<T>(T(1), T(2), T(0.5));
  ASSERT_EQ(hdo.configure(p), HarmonicDisturbanceObserver<T>::ConfigureResult::kOk);
  // l1 = 4 p, l4 = p^4 / w^2, l2 = 6 p^2 - w^2 - l4, l3 = 4 p (p^2 - w^2) / w (header).
  const double pole = 5.0;
  const double w[3] = {1.0, 2.0, 0.5};
  for (int i = 0; i < 3; ++i) {
    const double l4 = std::pow(pole, 4) / (w[i] * w[i]);
    const double scale = std::fmax(1.0, l4);
    EXPECT_NEAR(as_double(hdo.gains().l1[i]), 4 * pole, 1e-4) << i;
    EXPECT_NEAR(as_double(hdo.gains().l4[i]), l4, 1e-5 * scale) << i;
    EXPECT_NEAR(as_double(hdo.gains().l2[i]), 6 * pole * pole - w[i] * w[i] - l4, 1e-5 * scale) << i;
    EXPECT_NEAR(as_double(hdo.gains().l3[i]), 4 * pole * (pole * pole - w[i] * w[i]) / w[i], 1e-4) << i;
  }
}

TYPED_TEST(PositionObserverBranches, HdoRefusesEachBadTermAndKeepsItsGains) {
  using T = TypeParam;
  using Hdo = HarmonicDisturbanceObserver<T>;
  using R = typename Hdo::ConfigureResult;
  using P = typename Hdo::Params;
  Hdo hdo;
  const P good = hdo_params<T>();
  ASSERT_EQ(hdo.configure(good), R::kOk);
  const T l3_before = hdo.gains().l3.x();
  auto refused = [&](auto spoil, R expected, const char* what) {
    P p = good;
    spoil(p);
    EXPECT_EQ(hdo.configure(p), expected) << what;
    EXPECT_EQ(hdo.gains().l3.x(), l3_before) << what;
  };
  refused([](P& p) { p.pole_rad_s = T(0); }, R::kNonPositivePole, "pole 0");
  refused([](P& p) { p.pole_rad_s = not_non_negative<T>(); }, R::kNonPositivePole, "pole not finite");
  refused([](P& p) { p.mass_kg = T(-1); }, R::kNonPositiveMass, "mass");
  refused([](P& p) { p.mass_kg = not_non_negative<T>(); }, R::kNonPositiveMass, "mass not finite");
  for (int i = 0; i < 3; ++i) {
    refused([i](P& p) { p.disturbance_frequency_rad_s[i] = T(0); }, R::kNonPositiveFrequency, "frequency");
    refused([i](P& p) { p.disturbance_frequency_rad_s[i] = not_non_negative<T>(); }, R::kNonPositiveFrequency,
            "frequency not finite");
  }
  refused([](P& p) { p.max_step_s = not_non_negative<T>(); }, R::kInvalidMaxStep, "max step");
  refused([](P& p) { p.max_velocity_error_jump_m_s = not_finite<T>(); }, R::kInvalidJumpGate, "jump");
}

TYPED_TEST(PositionObserverBranches, HdoLeadOutsideItsRangeIsRefusedOnEveryAxis) {
  using T = TypeParam;
  HarmonicDisturbanceObserver<T> hdo;
  ASSERT_EQ(hdo.configure(hdo_params<T>()), HarmonicDisturbanceObserver<T>::ConfigureResult::kOk);
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<T>(T(0.1), T(0.1), T(0.1))));
  for (int i = 0; i < 3; ++i) {
    for (const T bad : {T(-0.01), T(0.26), not_non_negative<T>(), not_finite<T>()}) {
      Vec3<T> lead(T(0.05), T(0.05), T(0.05));
      lead[i] = bad;
      EXPECT_FALSE(hdo.set_feedforward_lead(lead)) << i;
    }
  }
  EXPECT_TRUE(hdo.set_feedforward_lead(Vec3<T>(T(0), T(0.25), T(0))));  // both ends inside
}

TYPED_TEST(PositionObserverBranches, HdoFirstSampleNotFiniteDoesNotStartIt) {
  using T = TypeParam;
  HarmonicDisturbanceObserver<T> hdo;
  ASSERT_EQ(hdo.configure(hdo_params<T>()), HarmonicDisturbanceObserver<T>::ConfigureResult::kOk);
  PositionObserverInput<T> bad;
  bad.known_acceleration_m_s2.y() = not_finite<T>();
  hdo.update(bad, T(0.005));
  EXPECT_FALSE(hdo.initialized());
  EXPECT_EQ(hdo.rejected_input_count(), 1U);
  // A first good sample 30 ms after the last step (> 20 ms): a gap as the very first step,
  // the state re-anchored on the sample with no disturbance yet.
  PositionObserverInput<T> good;
  good.velocity_error_m_s = Vec3<T>(T(0.2), T(0), T(0));
  hdo.update(good, T(0.03));
  EXPECT_TRUE(hdo.initialized());
  EXPECT_EQ(hdo.gap_count(), 1U);
  EXPECT_EQ(hdo.velocity_error_estimate_m_s().x(), T(0.2));
  EXPECT_EQ(hdo.disturbance_acceleration_m_s2().norm(), T(0));
}

TYPED_TEST(PositionObserverBranches, HdoGapRotatesTheHarmonicPairByTheElapsedPhase) {
  using T = TypeParam;
  using Hdo = HarmonicDisturbanceObserver<T>;
  Hdo hdo;
  ASSERT_EQ(hdo.configure(hdo_params<T>()), Hdo::ConfigureResult::kOk);
  // Lead 0.25 s: ahead = z2 cos(w d) + z3 sin(w d) gives z3 back from z2.
  const double w = 0.94, lead = 0.25, dt = 0.005;
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<T>(T(0.25), T(0.25), T(0.25))));
  // e_ddot = known + d(t), known = 0, d = sin(w t) on x: e_dot = (1 - cos(w t)) / w.
  int n = 0;
  PositionObserverInput<T> in;
  for (; n <= 2000; ++n) {
    in.velocity_error_m_s.x() = from_double<T>((1.0 - std::cos(w * n * dt)) / w);
    hdo.update(in, T(0.005));
  }
  const double z2 = as_double(hdo.harmonic_disturbance_acceleration_m_s2().x());
  const double ahead = as_double(hdo.disturbance_acceleration_ahead_m_s2().x());
  const double z3 = (ahead - z2 * std::cos(w * lead)) / std::sin(w * lead);
  const double amplitude = std::hypot(z2, z3);
  ASSERT_GT(amplitude, 0.5);  // the observer has locked on (true amplitude 1)
  // 0.4 s without an accepted sample (80 non-finite ones), then one: a gap of 0.405 s.
  in.velocity_error_m_s.x() = not_finite<T>();
  for (int k = 0; k < 80; ++k) hdo.update(in, T(0.005));
  in.velocity_error_m_s.x() = from_double<T>(0.0);
  hdo.update(in, T(0.005));
  EXPECT_EQ(hdo.gap_count(), 1U);
  const double elapsed = 0.405, phase = w * elapsed;
  const double expected = std::cos(phase) * z2 + std::sin(phase) * z3;
  // Exact rotation over the gap; the closing zero-innovation Euler step adds O((w dt)^2).
  EXPECT_NEAR(as_double(hdo.harmonic_disturbance_acceleration_m_s2().x()), expected, 2 * w * w * dt * dt + 1e-4);
}

TYPED_TEST(PositionObserverBranches, DifferentiatorReachesARampsSlopeAndHoldsOnBadInput) {
  using T = TypeParam;
  FilteredDifferentiator<T> d;
  d.configure({});
  // x = 2 t per axis at 1 kHz: after 50 ms (10 tau) the derivative is 2 to 5e-5.
  for (int n = 0; n <= 50; ++n) {
    const T x = from_double<T>(2e-3 * n);
    d.update(Vec3<T>(x, x, x), T(0.001));
  }
  EXPECT_NEAR(as_double(d.derivative().x()), 2.0, 1e-3);
  const T held = d.derivative().x();
  d.update(Vec3<T>(not_finite<T>(), T(0), T(0)), T(0.001));
  d.update(Vec3<T>(T(1), T(1), T(1)), T(0));
  d.update(Vec3<T>(T(1), T(1), T(1)), not_non_negative<T>());
  EXPECT_EQ(d.rejected_input_count(), 3U);
  EXPECT_EQ(d.derivative().x(), held);
}

}  // namespace
}  // namespace fc
