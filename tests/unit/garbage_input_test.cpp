// Regression tests for the defects the reliability issue found with a fuzzer: each failed
// before its fix (NaN out of the mixer, a controller frozen by one huge finite sample, a
// clamp that let NaN through).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/app/flight_controller.hpp"
#include "firmware/control/rotor_mixer.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {
namespace {

TEST(GarbageInput, ClampSendsNaNToTheLowerBound) {
  EXPECT_EQ(math::clamp(std::numeric_limits<float>::quiet_NaN(), 1.0F, 2.0F), 1.0F);
  EXPECT_EQ(math::clamp(std::numeric_limits<double>::quiet_NaN(), -3.0, 2.0), -3.0);
  EXPECT_EQ(math::clamp(1.5, 1.0, 2.0), 1.5);
  EXPECT_EQ(math::clamp(std::numeric_limits<double>::infinity(), 1.0, 2.0), 2.0);
}

TEST(GarbageInput, MixerOutputIsFiniteAndInRangeForHugeFiniteTorques) {
  RotorMixer<float> mixer;
  ASSERT_EQ(mixer.configure({}), RotorMixer<float>::ConfigureResult::kOk);
  // The fuzzer's case: the squared speeds overflow to inf - inf = NaN.
  const MixerOutput<float> out = mixer.mix(7.848F, Vec3<float>(1e34F, 0.0F, 1e33F));
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(out.rotor_speed_rad_s[i])) << i;
    EXPECT_GE(out.rotor_speed_rad_s[i], mixer.params().rotor_speed_min_rad_s) << i;
    EXPECT_LE(out.rotor_speed_rad_s[i], mixer.params().rotor_speed_max_rad_s) << i;
  }
  EXPECT_TRUE(out.saturated);
}

template <typename T>
VehicleState<T> level_at(T x, T y, T z) {
  VehicleState<T> s;
  s.position_m = {x, y, z};
  return s;
}

template <typename T>
PositionReference<T> hold_at(T x, T y, T z) {
  PositionReference<T> r;
  r.position_m = Vec3<T>(x, y, z);
  return r;
}

template <typename T>
class GarbageInputController : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(GarbageInputController, Scalars);

// A first sample with roll = max() used to start the command filter there; its next update
// overflowed to NaN and the rotors sat at their minimum for good. Now it is refused like
// NaN, and the controller flies the samples after it as if it had never come.
TYPED_TEST(GarbageInputController, HugeFiniteFirstSampleIsRefusedAndDoesNotFreezeTheLoop) {
  using T = TypeParam;
  for (const bool flight : {false, true}) {
    FlightController<T> garbage_first;
    FlightController<T> clean;
    const FlightControllerConfig<T> config = flight ? FlightControllerConfig<T>::flight() : FlightControllerConfig<T>::paper();
    ASSERT_EQ(garbage_first.configure(config), FlightController<T>::ConfigureResult::kOk);
    ASSERT_EQ(clean.configure(config), FlightController<T>::ConfigureResult::kOk);
    VehicleState<T> huge = level_at<T>(0, 0, -1);
    huge.euler_rad[0] = std::numeric_limits<T>::max();
    garbage_first.tick(huge, hold_at<T>(0, 0, -1));
    EXPECT_EQ(garbage_first.status().rejected_attitude_samples, 1U);
    EXPECT_EQ(garbage_first.status().rejected_position_samples, 1U);
    RotorCommand<T> a{};
    RotorCommand<T> b{};
    for (int k = 0; k < 200; ++k) {
      a = garbage_first.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
      b = clean.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
    }
    const T w_hover = std::sqrt(config.vehicle.mass_kg * config.vehicle.gravity_m_s2 /
                                (T(4) * config.vehicle.lift_coeff_N_s2));
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(a.rotor_speed_rad_s[i]));
      // Hovering at the reference: both controllers command hover speed.
      EXPECT_NEAR(double(a.rotor_speed_rad_s[i]), double(w_hover), 1e-2 * double(w_hover)) << flight;
      EXPECT_NEAR(double(b.rotor_speed_rad_s[i]), double(w_hover), 1e-2 * double(w_hover)) << flight;
    }
  }
}

TYPED_TEST(GarbageInputController, HugeFiniteMidFlightSamplesAreRefusedOnEveryChannel) {
  using T = TypeParam;
  FlightController<T> fc;
  ASSERT_EQ(fc.configure(FlightControllerConfig<T>::flight()), FlightController<T>::ConfigureResult::kOk);
  for (int k = 0; k < 50; ++k) fc.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
  const T big = std::numeric_limits<T>::max() / T(4);
  std::uint32_t expected_attitude = 0;
  for (int channel = 0; channel < 4; ++channel) {
    VehicleState<T> s = level_at<T>(0, 0, -1);
    if (channel == 0) s.position_m[0] = big;
    if (channel == 1) s.velocity_m_s[1] = big;
    if (channel == 2) s.euler_rad[2] = big;
    if (channel == 3) s.body_rate_rad_s[0] = big;
    const RotorCommand<T> cmd = fc.tick(s, hold_at<T>(0, 0, -1));
    if (channel >= 2) ++expected_attitude;
    for (T w : cmd.rotor_speed_rad_s) EXPECT_TRUE(std::isfinite(w)) << channel;
  }
  EXPECT_EQ(fc.status().rejected_attitude_samples, expected_attitude);
  for (int k = 0; k < 200; ++k) {
    const RotorCommand<T> cmd = fc.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
    for (T w : cmd.rotor_speed_rad_s) ASSERT_TRUE(std::isfinite(w));
  }
  EXPECT_EQ(fc.status().observer_resets, 0U);
}

}  // namespace
}  // namespace fc
