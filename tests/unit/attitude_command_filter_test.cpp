#include "firmware/control/attitude/attitude_command_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fc {
namespace {

// A critically damped second-order filter answers a unit step with
// 1 - (1 + wn t) exp(-wn t); its rate and acceleration are consistent with its angle.
TEST(AttitudeCommandFilter, StepResponseIsCriticallyDamped) {
  AttitudeCommandFilter<double> filter;
  filter.configure({40.0, 1.0});
  filter.initialize(Vec3<double>::Zero());
  const double dt = 1e-3;
  double worst = 0.0;
  double previous_rate = 0.0;
  double previous_accel = 0.0;
  for (int k = 0; k < 300; ++k) {
    // The command returned by call k is the one valid at t = k dt.
    const auto& c = filter.update(Vec3<double>(0.2, -0.1, 0.0), dt);
    const double t = k * dt;
    const double expected = 0.2 * (1.0 - (1.0 + 40.0 * t) * std::exp(-40.0 * t));
    worst = std::max(worst, std::abs(c.angle_rad[0] - expected));
    // Rate and acceleration of one tick are consistent with the next: the HOSM relies on it.
    if (k > 0) {
      EXPECT_NEAR(previous_accel, (c.rate_rad_s[0] - previous_rate) / dt, 1e-9);
    }
    previous_rate = c.rate_rad_s[0];
    previous_accel = c.accel_rad_s2[0];
  }
  // Semi-implicit Euler at wn dt = 0.04: a few per cent of the 0.2 rad step at most.
  EXPECT_LT(worst, 0.01 * 0.2 * 4);
  EXPECT_NEAR(filter.update(Vec3<double>(0.2, -0.1, 0.0), dt).angle_rad[0], 0.2, 1e-4);
}

TEST(AttitudeCommandFilter, YawTakesTheShortWayRoundPi) {
  AttitudeCommandFilter<float> filter;
  filter.configure({40.0f, 1.0f});
  filter.initialize(Vec3<float>(0.0f, 0.0f, 3.1f));
  for (int k = 0; k < 500; ++k) filter.update(Vec3<float>(0.0f, 0.0f, -3.1f), 1e-3f);
  // From +3.1 to -3.1 rad is 0.083 rad through +-pi, not 6.2 rad back through zero.
  EXPECT_NEAR(std::abs(filter.command().angle_rad[2]), 3.1f, 1e-3f);
}


// The whole path stays on the 0.083 rad arc through +-pi, moving upwards (3.1 -> pi ->
// -pi -> -3.1): without the wrap of the difference the end point would be the same but the
// path would sweep 6.2 rad back through zero.
TEST(AttitudeCommandFilter, YawPathIsTheShortArc) {
  AttitudeCommandFilter<double> filter;
  filter.configure({40.0, 1.0});
  filter.initialize(Vec3<double>(0.0, 0.0, 3.1));
  const double arc = 2.0 * (std::numbers::pi - 3.1);
  for (int k = 0; k < 500; ++k) {
    const auto& c = filter.update(Vec3<double>(0.0, 0.0, -3.1), 1e-3);
    const double travelled = std::remainder(c.angle_rad[2] - 3.1, 2.0 * std::numbers::pi);  // along the short arc
    EXPECT_GE(travelled, -1e-9) << "tick " << k;
    EXPECT_LE(travelled, arc + 1e-9) << "tick " << k;
    EXPECT_GE(c.rate_rad_s[2], 0.0) << "tick " << k;  // critically damped: never turns back
    EXPECT_LE(std::abs(c.angle_rad[2]), std::numbers::pi + 1e-12) << "tick " << k;  // the state stays wrapped
  }
}

}  // namespace
}  // namespace fc
