// The flight configuration's decimation filter (docs/derivation.md 21.6): the position loop
// sees the mean velocity of its period, a glitch between position ticks is left out of the
// mean and counted, the gate the mean is checked against widens with the position loop's,
// and a bad sample at the position tick is still rejected by the loop.
#include "firmware/app/flight_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fc {
namespace {

template <typename T>
class VelocityAveragingTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(VelocityAveragingTest, Scalars);

template <typename T>
FlightControllerConfig<T> flight_config(bool averaging) {
  FlightControllerConfig<T> c = FlightControllerConfig<T>::flight();
  c.average_velocity_over_position_period = averaging;
  return c;
}

template <typename T>
VehicleState<T> at_rest_with_velocity(T vx, T vy, T vz) {
  VehicleState<T> s;
  s.position_m = {T(0), T(0), T(-1)};
  s.velocity_m_s = {vx, vy, vz};
  return s;
}

template <typename T>
PositionReference<T> hold() {
  PositionReference<T> r;
  r.position_m = Vec3<T>(T(0), T(0), T(-1));
  return r;
}

constexpr double kVx = 0.05, kVy = -0.02, kVz = 0.01;

template <typename T>
double request_difference(FlightController<T>& a, FlightController<T>& b) {
  return double((a.status().requested_accel_m_s2 - b.status().requested_accel_m_s2).cwiseAbs().maxCoeff());
}

TYPED_TEST(VelocityAveragingTest, TheMeanNotTheLastSampleIsWhatTheLoopSees) {
  using T = TypeParam;
  // Offsets with zero mean whose LAST sample of each period is large: the filtered loop
  // must ask for what the steady one asks, the unfiltered loop must not.
  FlightController<T> steady, noisy, noisy_unaveraged;
  ASSERT_EQ(steady.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  ASSERT_EQ(noisy.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  ASSERT_EQ(noisy_unaveraged.configure(flight_config<T>(false)), FlightController<T>::ConfigureResult::kOk);
  static constexpr int kPattern[5] = {-1, -1, -1, -1, 4};  // ticks 5n+1 .. 5n+5
  double worst_averaged = 0, worst_unaveraged = 0;
  for (int k = 0; k < 501; ++k) {
    const T d = k == 0 ? T(0) : T(0.02) * T(kPattern[(k - 1) % 5]);
    steady.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
    noisy.tick(at_rest_with_velocity<T>(T(kVx) + d, T(kVy), T(kVz)), hold<T>());
    noisy_unaveraged.tick(at_rest_with_velocity<T>(T(kVx) + d, T(kVy), T(kVz)), hold<T>());
    if (k % 5 == 0 && k > 0) {
      worst_averaged = std::max(worst_averaged, request_difference(steady, noisy));
      worst_unaveraged = std::max(worst_unaveraged, request_difference(steady, noisy_unaveraged));
    }
  }
  EXPECT_LT(worst_averaged, 50 * double(std::numeric_limits<T>::epsilon()));
  // An 8 cm/s velocity error moves the request by at least the law's damping times it.
  EXPECT_GT(worst_unaveraged, 1e-2);
}

TYPED_TEST(VelocityAveragingTest, AGlitchBetweenPositionTicksIsLeftOutAndCounted) {
  using T = TypeParam;
  FlightController<T> steady, glitched;
  ASSERT_EQ(steady.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  ASSERT_EQ(glitched.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  std::uint32_t glitches = 0;
  double worst = 0;
  for (int k = 0; k < 301; ++k) {
    // 5 m/s on one intermediate tick of every tenth period: far beyond the 0.3 m/s gate.
    const bool glitch = k > 5 && k % 50 == 7;
    glitches += glitch ? 1U : 0U;
    steady.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
    glitched.tick(at_rest_with_velocity<T>(T(kVx) + (glitch ? T(5) : T(0)), T(kVy), T(kVz)), hold<T>());
    if (k % 5 == 0) worst = std::max(worst, request_difference(steady, glitched));
  }
  ASSERT_GT(glitches, 0U);
  EXPECT_EQ(glitched.status().velocity_samples_left_out_of_mean, glitches);
  // The four clean samples of the period have the steady mean.
  EXPECT_LT(worst, 50 * double(std::numeric_limits<T>::epsilon()));
}

TYPED_TEST(VelocityAveragingTest, TheMeansGateWidensWithEachRejectionOfThePositionLoop) {
  using T = TypeParam;
  // A real 0.45 m/s change at tick 11, beyond the 0.3 m/s gate (position ticks 0, 5, 10, ...):
  // ticks 11-14 are left out of the mean, and so is tick 15, whose sample the position loop
  // then refuses (one rejection: the gate widens to 2 x 0.3 = 0.6 m/s). The 1 kHz side's copy
  // of the gate widens with it, so ticks 16-20 enter the mean, and tick 20's mean is accepted.
  // With the copy left at 0.3 m/s, ticks 16-20 would be left out as well (10 in all).
  FlightController<T> fc;
  ASSERT_EQ(fc.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  for (int k = 0; k <= 10; ++k) fc.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
  for (int k = 11; k <= 30; ++k) fc.tick(at_rest_with_velocity<T>(T(kVx) + T(0.45), T(kVy), T(kVz)), hold<T>());
  EXPECT_EQ(fc.status().velocity_samples_left_out_of_mean, 5U);
  EXPECT_EQ(fc.status().implausible_position_samples, 1U);
}

TYPED_TEST(VelocityAveragingTest, ABadSampleAtThePositionTickIsRejectedNotAveragedAway) {
  using T = TypeParam;
  FlightController<T> fc;
  ASSERT_EQ(fc.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  for (int k = 0; k < 10; ++k) fc.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
  const std::uint32_t rejected_before = fc.status().rejected_position_samples;
  // Ticks 10..14 are clean, tick 15 runs the position loop with a NaN velocity: the clean
  // mean of 11..14 must not stand in for it.
  for (int k = 10; k < 15; ++k) fc.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
  fc.tick(at_rest_with_velocity<T>(std::numeric_limits<T>::quiet_NaN(), T(kVy), T(kVz)), hold<T>());
  EXPECT_EQ(fc.status().rejected_position_samples, rejected_before + 1U);
  EXPECT_TRUE(fc.status().requested_accel_m_s2.allFinite());
}

TYPED_TEST(VelocityAveragingTest, ResetForgetsThePartialPeriod) {
  using T = TypeParam;
  FlightController<T> used, fresh;
  ASSERT_EQ(used.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  ASSERT_EQ(fresh.configure(flight_config<T>(true)), FlightController<T>::ConfigureResult::kOk);
  // Leave three samples of a large velocity in the running sum, then reset.
  for (int k = 0; k < 8; ++k) used.tick(at_rest_with_velocity<T>(T(0.25), T(0), T(0)), hold<T>());
  used.reset();
  for (int k = 0; k < 11; ++k) {
    const RotorCommand<T> a = used.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
    const RotorCommand<T> b = fresh.tick(at_rest_with_velocity<T>(T(kVx), T(kVy), T(kVz)), hold<T>());
    for (std::size_t i = 0; i < kRotorCount; ++i) EXPECT_EQ(a.rotor_speed_rad_s[i], b.rotor_speed_rad_s[i]) << k;
  }
}

}  // namespace
}  // namespace fc
