// The estimation core's refusals and less-travelled outcomes in every scalar the core is
// instantiated for (float, double and fc::Q32, which the fixed-point core flies):
// - ObserverSampleGate: each configure refusal keeps the previous configuration; each reject
//   reason counts, keeps the anchor, and (for a finite dt) carries its time to the next
//   accepted sample; a gap is counted and spans the carried time.
// - HigherOrderSlidingModeObserver: a refused gain on any channel keeps the observer; each
//   non-finite input and a non-positive dt is counted and leaves the state; both
//   discretisations recover a constant disturbance from a large initial error (Levant's
//   finite-time convergence, docs/derivation.md "HOSM discretisation").
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/higher_order_sliding_mode_observer.hpp"
#include "firmware/estimation/observer_sample_gate.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;
using scalar_test::not_finite;

template <typename T>
class ObserverBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(ObserverBranches, Scalars);

template <typename T>
PositionObserverInput<T> sample(T velocity_error_x_m_s) {
  PositionObserverInput<T> in;
  in.velocity_error_m_s.x() = velocity_error_x_m_s;
  return in;
}

TYPED_TEST(ObserverBranches, GateConfigureRefusalsKeepThePreviousConfiguration) {
  using T = TypeParam;
  using Gate = ObserverSampleGate<T>;
  using R = typename Gate::ConfigureResult;
  Gate gate;
  ASSERT_EQ(gate.configure(T(0.01), T(0.5), T(20)), R::kOk);
  ASSERT_TRUE(gate.gap_handling_on());
  EXPECT_EQ(gate.configure(scalar_test::not_non_negative<T>(), T(0.5), T(20)),
            R::kInvalidMaxStep);
  EXPECT_EQ(gate.configure(T(-1), T(0.5), T(20)), R::kInvalidMaxStep);
  EXPECT_EQ(gate.configure(T(0.01), T(-1), T(20)), R::kInvalidJumpGate);
  EXPECT_EQ(gate.configure(T(0.01), not_finite<T>(), T(20)), R::kInvalidJumpGate);
  for (const T bad_rate : {T(0), T(-1), not_finite<T>()}) {
    EXPECT_EQ(gate.configure(T(0.01), T(0.5), bad_rate), R::kInvalidJumpGate);
  }
  // Still the first configuration: gaps handled, the gate on (a 1 m/s jump refused).
  EXPECT_TRUE(gate.gap_handling_on());
  EXPECT_EQ(gate.judge(sample<T>(T(1)), T(0.005)).verdict, Gate::Verdict::kReject);
  // A gate off (jump 0) needs no rate; +inf (Q32: its saturated maximum) turns gaps off.
  EXPECT_EQ(gate.configure(scalar_test::infinite<T>(), T(0), T(0)), R::kOk);
  EXPECT_FALSE(gate.gap_handling_on());
  EXPECT_EQ(gate.judge(sample<T>(T(1)), T(0.005)).verdict, Gate::Verdict::kStep);
}

TYPED_TEST(ObserverBranches, GateRejectsCountCarryTimeAndTheGapSpansIt) {
  using T = TypeParam;
  using Gate = ObserverSampleGate<T>;
  Gate gate;
  ASSERT_EQ(gate.configure(T(0.022), T(0.5), T(20)), Gate::ConfigureResult::kOk);
  gate.anchor(Vec3<T>::Zero());
  // A bad dt: rejected and counted, no time carried (it is not a time).
  for (const T bad_dt : {not_finite<T>(), T(0), T(-0.005)}) {
    EXPECT_EQ(gate.judge(sample<T>(T(0)), bad_dt).verdict, Gate::Verdict::kReject);
  }
  EXPECT_EQ(gate.rejected_count(), 3U);
  typename Gate::Decision d = gate.judge(sample<T>(T(0)), T(0.005));
  EXPECT_EQ(d.verdict, Gate::Verdict::kStep);
  EXPECT_EQ(d.step_s, T(0.005));
  // A non-finite input in each field: rejected, counted, its 5 ms carried.
  PositionObserverInput<T> bad_known;
  bad_known.known_acceleration_m_s2.y() = not_finite<T>();
  EXPECT_EQ(gate.judge(bad_known, T(0.005)).verdict, Gate::Verdict::kReject);
  EXPECT_EQ(gate.judge(sample<T>(not_finite<T>()), T(0.005)).verdict, Gate::Verdict::kReject);
  EXPECT_EQ(gate.rejected_count(), 5U);
  // A jump of 0.85 m/s: with the 10 ms carried, over 0.5 + 20 * 0.015 = 0.8, refused and
  // carried; 5 ms later (0.5 + 20 * 0.02 = 0.9) it passes; 20 ms is not over the 22 ms max
  // step, so an ordinary step over all of it.
  EXPECT_EQ(gate.judge(sample<T>(T(0.85)), T(0.005)).verdict, Gate::Verdict::kReject);
  EXPECT_EQ(gate.rejected_count(), 6U);
  d = gate.judge(sample<T>(T(0.85)), T(0.005));
  EXPECT_EQ(d.verdict, Gate::Verdict::kStep);
  EXPECT_NEAR(as_double(d.step_s), 0.02, 1e-6);
  EXPECT_EQ(gate.gap_count(), 0U);
  // Four rejected (non-finite) samples, then an accepted one: 25 ms > 22 ms, a gap over all of it.
  for (int i = 0; i < 4; ++i) gate.judge(sample<T>(not_finite<T>()), T(0.005));
  d = gate.judge(sample<T>(T(0.85)), T(0.005));
  EXPECT_EQ(d.verdict, Gate::Verdict::kGap);
  EXPECT_NEAR(as_double(d.step_s), 0.025, 1e-6);
  EXPECT_EQ(gate.gap_count(), 1U);
  EXPECT_EQ(gate.rejected_count(), 10U);
}

TYPED_TEST(ObserverBranches, GateOffStepsByDtAlone) {
  using T = TypeParam;
  using Gate = ObserverSampleGate<T>;
  Gate gate;
  ASSERT_EQ(gate.configure(T(0), T(0), T(0)), Gate::ConfigureResult::kOk);
  EXPECT_FALSE(gate.gap_handling_on());
  gate.judge(sample<T>(not_finite<T>()), T(0.005));  // carried, but gaps are off
  const typename Gate::Decision d = gate.judge(sample<T>(T(100)), T(0.005));
  EXPECT_EQ(d.verdict, Gate::Verdict::kStep);
  EXPECT_EQ(d.step_s, T(0.005));
}

template <typename T>
typename HigherOrderSlidingModeObserver<T>::Params hosm_params(HosmDiscretisation scheme) {
  typename HigherOrderSlidingModeObserver<T>::Params p;
  p.lipschitz_rad_s3 = Vec3<T>(T(100), T(100), T(100));
  p.discretisation = scheme;
  return p;
}

TYPED_TEST(ObserverBranches, HosmRefusesANonPositiveGainOnAnyChannelAndKeepsItsState) {
  using T = TypeParam;
  using Hosm = HigherOrderSlidingModeObserver<T>;
  Hosm h;
  ASSERT_EQ(h.configure(hosm_params<T>(HosmDiscretisation::kImplicitEuler)), Hosm::ConfigureResult::kOk);
  h.initialize(Vec3<T>(T(0.1), T(0.2), T(0.3)), Vec3<T>::Zero());
  for (int channel = 0; channel < 3; ++channel) {
    for (const T bad : {T(0), T(-1), scalar_test::not_non_negative<T>()}) {
      typename Hosm::Params p = hosm_params<T>(HosmDiscretisation::kImplicitEuler);
      p.lipschitz_rad_s3[channel] = bad;
      EXPECT_EQ(h.configure(p), Hosm::ConfigureResult::kNonPositiveGain) << channel;
    }
  }
  EXPECT_TRUE(h.initialized());  // a refused configure does not reset
  EXPECT_EQ(h.error_estimate_rad().z(), T(0.3));
}

TYPED_TEST(ObserverBranches, HosmCountsEachBadInputAndKeepsItsState) {
  using T = TypeParam;
  using Hosm = HigherOrderSlidingModeObserver<T>;
  for (const HosmDiscretisation scheme : {HosmDiscretisation::kImplicitEuler, HosmDiscretisation::kExplicitEuler}) {
    Hosm h;
    ASSERT_EQ(h.configure(hosm_params<T>(scheme)), Hosm::ConfigureResult::kOk);
    h.initialize(Vec3<T>(T(0.1), T(0), T(0)), Vec3<T>(T(0.5), T(0), T(0)));
    for (int k = 0; k < 3; ++k) {
      Vec3<T> bad = Vec3<T>::Zero();
      bad[k] = not_finite<T>();
      h.update(bad, Vec3<T>::Zero(), T(0.001));
      h.update(Vec3<T>::Zero(), bad, T(0.001));
    }
    h.update(Vec3<T>::Zero(), Vec3<T>::Zero(), T(0));
    h.update(Vec3<T>::Zero(), Vec3<T>::Zero(), T(-0.001));
    EXPECT_EQ(h.rejected_input_count(), 8U);
    EXPECT_EQ(h.error_estimate_rad().x(), T(0.1));
    EXPECT_EQ(h.error_rate_estimate_rad_s().x(), T(0.5));
    EXPECT_EQ(h.lumped_disturbance_rad_s2().x(), T(0));
  }
}

TYPED_TEST(ObserverBranches, HosmBothSchemesRecoverAConstantDisturbanceFromALargeInitialError) {
  using T = TypeParam;
  using Hosm = HigherOrderSlidingModeObserver<T>;
  // The known input says e_ddot = -D, the error stays at 0.1 rad: the lumped disturbance is
  // D = (2, -1, 0.5) rad/s^2 and e_dot = 0. The observer starts 0.1 rad off (outside the
  // sliding set: the Newton branch) and at rest. (A constant error keeps float's resolution
  // of e fine: a growing e = D t^2 / 2 would be differentiated twice at ulp(e) / dt^2.)
  const double disturbance[3] = {2.0, -1.0, 0.5};
  Vec3<T> known;
  for (int j = 0; j < 3; ++j) known[j] = scalar_test::from_double<T>(-disturbance[j]);
  const Vec3<T> e(T(0.1), T(0.1), T(0.1));
  for (const HosmDiscretisation scheme : {HosmDiscretisation::kImplicitEuler, HosmDiscretisation::kExplicitEuler}) {
    Hosm h;
    ASSERT_EQ(h.configure(hosm_params<T>(scheme)), Hosm::ConfigureResult::kOk);
    h.initialize(Vec3<T>::Zero(), Vec3<T>::Zero());
    for (int n = 1; n <= 3000; ++n) h.update(e, known, T(0.001));
    // Explicit Euler chatters by 1.1 L dt = 0.11 rad/s^2 per step; the implicit scheme does not.
    const double bound = scheme == HosmDiscretisation::kExplicitEuler ? 0.3 : 0.05;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(as_double(h.lumped_disturbance_rad_s2()[j]), disturbance[j], bound) << j;
      EXPECT_NEAR(as_double(h.error_rate_estimate_rad_s()[j]), 0.0, 0.05) << j;
      EXPECT_NEAR(as_double(h.error_estimate_rad()[j]), 0.1, 1e-3) << j;
    }
    EXPECT_EQ(h.rejected_input_count(), 0U);
  }
}

}  // namespace
}  // namespace fc
