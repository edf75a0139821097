// Regression tests for the defects the reliability issue found with a fuzzer: each failed
// before its fix (NaN out of the mixer, a controller frozen by one huge finite sample, a
// clamp that let NaN through).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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

// The entrance's plausibility bounds (docs/derivation.md section 16), channel by channel: a
// state with one component NaN, infinite or beyond its bound in either direction is refused
// by the position loop (counted once per position tick) and, when the component is an
// attitude one, by the attitude loop too (counted each tick, the last command held exactly).
template <typename T>
struct StateChannel {
  const char* name;
  std::array<T, 3> VehicleState<T>::*field;
  T bound;
  bool attitude;
};

template <typename T>
std::vector<T> beyond(T bound) {
  return {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
          -std::numeric_limits<T>::infinity(), T(2) * bound, T(-2) * bound};
}

TYPED_TEST(GarbageInputController, EveryStateChannelBeyondItsBoundIsRefusedAndCounted) {
  using T = TypeParam;
  const StateChannel<T> channels[] = {
      {"position", &VehicleState<T>::position_m, T(1e4), false},
      {"velocity", &VehicleState<T>::velocity_m_s, T(200), false},
      {"euler", &VehicleState<T>::euler_rad, T(1e3), true},
      {"body rate", &VehicleState<T>::body_rate_rad_s, T(100), true},
  };
  for (const bool flight : {false, true}) {
    const FlightControllerConfig<T> config = flight ? FlightControllerConfig<T>::flight() : FlightControllerConfig<T>::paper();
    const int divider = config.position_divider;
    for (const StateChannel<T>& ch : channels) {
      for (std::size_t axis = 0; axis < 3; ++axis) {
        for (const T bad : beyond(ch.bound)) {
          FlightController<T> fc;
          ASSERT_EQ(fc.configure(config), FlightController<T>::ConfigureResult::kOk);
          RotorCommand<T> held{};
          for (int k = 0; k < 4 * divider; ++k) held = fc.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
          VehicleState<T> s = level_at<T>(0, 0, -1);
          (s.*ch.field)[axis] = bad;
          for (int k = 0; k < divider; ++k) {  // one position tick, `divider` attitude ticks
            const RotorCommand<T> cmd = fc.tick(s, hold_at<T>(0, 0, -1));
            for (std::size_t i = 0; i < 4; ++i) {
              ASSERT_TRUE(std::isfinite(cmd.rotor_speed_rad_s[i]));
              if (ch.attitude) {
                EXPECT_EQ(cmd.rotor_speed_rad_s[i], held.rotor_speed_rad_s[i]) << ch.name;
              }
            }
          }
          EXPECT_EQ(fc.status().rejected_position_samples, 1U) << ch.name << axis << " " << bad << " " << flight;
          EXPECT_EQ(fc.status().rejected_attitude_samples, ch.attitude ? std::uint32_t(divider) : 0U)
              << ch.name << axis << " " << bad << " " << flight;
          EXPECT_EQ(fc.status().implausible_position_samples, 0U);
        }
      }
    }
  }
}

// The reference likewise: its position, velocity and acceleration per axis and its yaw. A bad
// yaw reference is refused by both loops (the attitude loop tracks it); the others by the
// position loop only, whose last setpoint the attitude loop keeps flying.
TYPED_TEST(GarbageInputController, EveryReferenceChannelBeyondItsBoundIsRefusedAndCounted) {
  using T = TypeParam;
  struct Channel {
    const char* name;
    Vec3<T> PositionReference<T>::*field;
    T bound;
  };
  const Channel channels[] = {{"position", &PositionReference<T>::position_m, T(1e4)},
                              {"velocity", &PositionReference<T>::velocity_m_s, T(200)},
                              {"acceleration", &PositionReference<T>::accel_m_s2, T(1e3)}};
  for (const bool flight : {false, true}) {
    const FlightControllerConfig<T> config = flight ? FlightControllerConfig<T>::flight() : FlightControllerConfig<T>::paper();
    const int divider = config.position_divider;
    // Index 3 x 3 + k: the yaw reference.
    for (std::size_t c = 0; c < 4; ++c) {
      for (std::size_t axis = 0; axis < (c < 3 ? 3U : 1U); ++axis) {
        for (const T bad : beyond(c < 3 ? channels[c].bound : T(1e3))) {
          FlightController<T> fc;
          ASSERT_EQ(fc.configure(config), FlightController<T>::ConfigureResult::kOk);
          RotorCommand<T> held{};
          for (int k = 0; k < 4 * divider; ++k) held = fc.tick(level_at<T>(0, 0, -1), hold_at<T>(0, 0, -1));
          PositionReference<T> r = hold_at<T>(0, 0, -1);
          if (c < 3) {
            (r.*channels[c].field)[static_cast<int>(axis)] = bad;
          } else {
            r.yaw_rad = bad;
          }
          for (int k = 0; k < divider; ++k) {
            const RotorCommand<T> cmd = fc.tick(level_at<T>(0, 0, -1), r);
            for (std::size_t i = 0; i < 4; ++i) {
              ASSERT_TRUE(std::isfinite(cmd.rotor_speed_rad_s[i]));
              // The attitude loop flies the setpoint it had (or holds the command): hover.
              EXPECT_NEAR(double(cmd.rotor_speed_rad_s[i]), double(held.rotor_speed_rad_s[i]),
                          1e-3 * double(held.rotor_speed_rad_s[i]));
            }
          }
          const char* name = c < 3 ? channels[c].name : "yaw";
          EXPECT_EQ(fc.status().rejected_position_samples, 1U) << name << axis << " " << bad << " " << flight;
          EXPECT_EQ(fc.status().rejected_attitude_samples, c == 3 ? std::uint32_t(divider) : 0U)
              << name << " " << bad << " " << flight;
        }
      }
    }
  }
}

}  // namespace
}  // namespace fc
