// The control core's refusals and limits in every scalar the core is instantiated for
// (float, double and fc::Q32, which the fixed-point core flies):
// - ThrustVectorInversion: each configure refusal (term by term) keeps the previous
//   parameters; a non-finite request or yaw is replaced by hover and counted; the tilt and
//   the lift ceiling each bind where the header's limits put them.
// - RotorMixer: each configure refusal keeps the previous parameters; a non-finite request
//   before any valid one gives every rotor its minimum speed (counted); every output lies in
//   [w_min, w_max] and a saturated request is counted.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/rotor_mixer.hpp"
#include "firmware/control/thrust_vector_inversion.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;
using scalar_test::not_finite;
using scalar_test::not_non_negative;

template <typename T>
class ControlBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(ControlBranches, Scalars);

TYPED_TEST(ControlBranches, InversionRefusesEachBadTermAndKeepsItsParameters) {
  using T = TypeParam;
  using Tvi = ThrustVectorInversion<T>;
  using R = typename Tvi::ConfigureResult;
  Tvi tvi;
  typename Tvi::Params good;
  good.mass_kg = T(1);
  ASSERT_EQ(tvi.configure(good), R::kOk);
  auto refused = [&](auto spoil, R expected, const char* what) {
    typename Tvi::Params p = good;
    spoil(p);
    EXPECT_EQ(tvi.configure(p), expected) << what;
    EXPECT_EQ(tvi.params().mass_kg, T(1)) << what;
    EXPECT_EQ(tvi.params().lift_max_N, good.lift_max_N) << what;
  };
  using P = typename Tvi::Params;
  refused([](P& p) { p.mass_kg = T(0); }, R::kBadMass, "mass 0");
  refused([](P& p) { p.mass_kg = not_non_negative<T>(); }, R::kBadMass, "mass not finite");
  refused([](P& p) { p.gravity_m_s2 = T(0); }, R::kBadMass, "gravity 0");
  refused([](P& p) { p.tilt_max_rad = T(0); }, R::kBadTilt, "tilt 0");
  refused([](P& p) { p.tilt_max_rad = T(1.4); }, R::kBadTilt, "tilt 1.4");
  refused([](P& p) { p.tilt_max_rad = not_non_negative<T>(); }, R::kBadTilt, "tilt not finite");
  refused([](P& p) { p.lift_min_N = T(0); }, R::kBadLiftRange, "lift min 0");
  refused([](P& p) { p.lift_max_N = p.lift_min_N; }, R::kBadLiftRange, "lift max = min");
}

TYPED_TEST(ControlBranches, InversionReplacesANonFiniteRequestOrYawByHoverAndCounts) {
  using T = TypeParam;
  ThrustVectorInversion<T> tvi;
  ASSERT_EQ(tvi.configure({}), ThrustVectorInversion<T>::ConfigureResult::kOk);
  const T weight_N = T(0.8) * T(9.81);
  for (int k = 0; k < 4; ++k) {
    Vec3<T> a(T(1), T(-1), T(0.5));
    T yaw = T(0.3);
    if (k < 3) {
      a[k] = not_finite<T>();
    } else {
      yaw = not_finite<T>();
    }
    const ThrustVectorCommand<T> out = tvi.invert(a, yaw);
    EXPECT_EQ(tvi.rejected_input_count(), static_cast<std::uint32_t>(k + 1));
    EXPECT_NEAR(as_double(out.lift_N), as_double(weight_N), 1e-5) << k;
    EXPECT_NEAR(as_double(out.roll_rad), 0.0, 1e-6) << k;
    EXPECT_NEAR(as_double(out.pitch_rad), 0.0, 1e-6) << k;
    EXPECT_NEAR(as_double(out.achieved_accel_m_s2.norm()), 0.0, 1e-6) << k;
    EXPECT_FALSE(out.tilt_limited);
    EXPECT_FALSE(out.thrust_limited);
  }
}

TYPED_TEST(ControlBranches, InversionLimitsTiltAtTheTiltTermAndThrustAtTheLiftTerm) {
  using T = TypeParam;
  using Tvi = ThrustVectorInversion<T>;
  Tvi tvi;
  typename Tvi::Params p;  // 0.8 kg, 45 deg, lift 0.25 .. 2.5 weight
  ASSERT_EQ(tvi.configure(p), Tvi::ConfigureResult::kOk);
  // Hover altitude, 20 m/s^2 sideways: the tilt term g tan 45 = g binds (lift term 2.29 g).
  ThrustVectorCommand<T> out = tvi.invert(Vec3<T>(T(20), T(0), T(0)), T(0));
  EXPECT_TRUE(out.tilt_limited);
  EXPECT_FALSE(out.thrust_limited);
  EXPECT_NEAR(as_double(out.pitch_rad), -std::atan(1.0) * 1.0, 1e-4);  // 45 deg, nose down for +x
  EXPECT_NEAR(as_double(out.achieved_accel_m_s2.x()), 9.81, 1e-4);
  // Tilt 1.3 rad (tan 3.6) and a climb of 10 m/s^2: f_z = -19.81, the lift term
  // sqrt(24.525^2 - 19.81^2) = 14.46 < the tilt term 71: the thrust ceiling binds.
  p.tilt_max_rad = T(1.3);
  ASSERT_EQ(tvi.configure(p), Tvi::ConfigureResult::kOk);
  out = tvi.invert(Vec3<T>(T(0), T(30), T(-10)), T(0));
  EXPECT_FALSE(out.tilt_limited);
  EXPECT_TRUE(out.thrust_limited);
  const double lift_max_m_s2 = 2.5 * 9.81;
  EXPECT_NEAR(as_double(out.achieved_accel_m_s2.y()), std::sqrt(lift_max_m_s2 * lift_max_m_s2 - 19.81 * 19.81), 1e-3);
  EXPECT_NEAR(as_double(out.lift_N), 2.5 * 0.8 * 9.81, 1e-3);
  // A fall faster than gravity asks for negative lift: clamped to the lift floor.
  out = tvi.invert(Vec3<T>(T(0), T(0), T(15)), T(0));
  EXPECT_TRUE(out.thrust_limited);
  EXPECT_NEAR(as_double(out.lift_N), 0.25 * 0.8 * 9.81, 1e-4);
}

TYPED_TEST(ControlBranches, MixerRefusesEachBadTermAndKeepsItsParameters) {
  using T = TypeParam;
  using Mixer = RotorMixer<T>;
  using R = typename Mixer::ConfigureResult;
  using P = typename Mixer::Params;
  Mixer mixer;
  P good;
  good.rotor_speed_max_rad_s = T(600);
  ASSERT_EQ(mixer.configure(good), R::kOk);
  auto refused = [&](auto spoil, R expected, const char* what) {
    P p = good;
    spoil(p);
    EXPECT_EQ(mixer.configure(p), expected) << what;
    EXPECT_EQ(mixer.params().rotor_speed_max_rad_s, T(600)) << what;
  };
  refused([](P& p) { p.lift_coeff_N_s2 = T(0); }, R::kBadCoefficient, "C_L 0");
  refused([](P& p) { p.lift_coeff_N_s2 = not_non_negative<T>(); }, R::kBadCoefficient, "C_L not finite");
  refused([](P& p) { p.yaw_torque_coeff_N_m_s2 = T(0); }, R::kBadCoefficient, "b 0");
  refused([](P& p) { p.arm_length_m = T(-1); }, R::kBadCoefficient, "arm < 0");
  refused([](P& p) { p.rotor_speed_min_rad_s = T(-1); }, R::kBadSpeedRange, "w_min < 0");
  refused([](P& p) { p.rotor_speed_min_rad_s = not_non_negative<T>(); }, R::kBadSpeedRange, "w_min not finite");
  refused([](P& p) { p.rotor_speed_max_rad_s = p.rotor_speed_min_rad_s; }, R::kBadSpeedRange, "w_max = w_min");
}

TYPED_TEST(ControlBranches, MixerBeforeAnyValidRequestGivesEveryRotorItsMinimum) {
  using T = TypeParam;
  RotorMixer<T> mixer;
  ASSERT_EQ(mixer.configure({}), RotorMixer<T>::ConfigureResult::kOk);
  Vec3<T> torque = Vec3<T>::Zero();
  torque.y() = not_finite<T>();
  const MixerOutput<T> out = mixer.mix(T(5), torque);
  EXPECT_EQ(mixer.rejected_input_count(), 1U);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(as_double(out.rotor_speed_rad_s[i]), 60.0, 1e-4) << i;
  EXPECT_TRUE(out.saturated);  // zero lift is under the idle floor
  // After a valid request, a non-finite one repeats it.
  const MixerOutput<T> hover = mixer.mix(T(0.8) * T(9.81), Vec3<T>::Zero());
  EXPECT_FALSE(hover.saturated);
  const MixerOutput<T> repeated = mixer.mix(not_finite<T>(), Vec3<T>::Zero());
  EXPECT_EQ(mixer.rejected_input_count(), 2U);
  EXPECT_TRUE(repeated.rotor_speed_rad_s == hover.rotor_speed_rad_s);
}

TYPED_TEST(ControlBranches, MixerOutputStaysInItsRangeAndSaturationIsCounted) {
  using T = TypeParam;
  RotorMixer<T> mixer;
  ASSERT_EQ(mixer.configure({}), RotorMixer<T>::ConfigureResult::kOk);
  // Hover: A/4 per rotor, w = sqrt(m g / (4 C_L)) = 257 rad/s, unsaturated, Eq. (1) gives back m g.
  const MixerOutput<T> hover = mixer.mix(T(0.8) * T(9.81), Vec3<T>::Zero());
  const double w_hover = std::sqrt(0.8 * 9.81 / (4 * 2.98e-5));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(as_double(hover.rotor_speed_rad_s[i]), w_hover, 1e-2);
  EXPECT_NEAR(as_double(hover.achieved_lift_N), 0.8 * 9.81, 1e-3);
  EXPECT_EQ(mixer.saturation_count(), 0U);
  // A roll torque no rotor pair can give, and a lift above four rotors at w_max: clamped.
  const MixerOutput<T> big = mixer.mix(T(40), Vec3<T>(T(1), T(0), T(-0.1)));
  EXPECT_TRUE(big.saturated);
  EXPECT_EQ(mixer.saturation_count(), 1U);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(as_double(big.rotor_speed_rad_s[i]), 60.0 - 1e-6) << i;
    EXPECT_LE(as_double(big.rotor_speed_rad_s[i]), 500.0 + 1e-6) << i;
  }
  EXPECT_LE(as_double(big.achieved_lift_N), 4 * 2.98e-5 * 500.0 * 500.0 + 1e-3);
}

}  // namespace
}  // namespace fc
