// The yaw error of attitude_tick is wrapped to (-pi, pi], so a reference and a measurement
// on either side of +-pi ask for the short way round. The attitude loop does not depend on
// yaw itself (W has no psi; at hover the thrust vector is vertical), so the case near +-pi
// must command exactly what the same geometry shifted by pi commands near zero.
// Deleting the wrap of attitude_tick or the command filter's difference wrap fails this test
// (table in ppc_position_law_test.cpp).
#include "firmware/app/flight_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fc {
namespace {

constexpr double kPi = std::numbers::pi;

VehicleState<double> hovering_with_yaw(double yaw_rad) {
  VehicleState<double> s;
  s.position_m = {0.0, 0.0, -1.0};
  s.euler_rad = {0.0, 0.0, yaw_rad};
  return s;
}

PositionReference<double> hold_with_yaw(double yaw_rad) {
  PositionReference<double> r;
  r.position_m = Vec3<double>(0.0, 0.0, -1.0);
  r.yaw_rad = yaw_rad;
  return r;
}

double yaw_torque_N_m(const FlightControllerConfig<double>& c, const RotorCommand<double>& cmd) {
  // Eq. (1), yaw row: C_D (w1^2 - w2^2 + w3^2 - w4^2).
  const auto& w = cmd.rotor_speed_rad_s;
  return c.vehicle.yaw_torque_coeff_N_m_s2 * (w[0] * w[0] - w[1] * w[1] + w[2] * w[2] - w[3] * w[3]);
}

TEST(YawWrap, ReferenceAcrossPiTakesTheShortWayRound) {
  const double offset = 0.05;  // measured -pi + 0.05, reference pi - 0.05: 0.1 rad apart
  for (PositionLawKind law : kAllPositionLaws) {
    FlightControllerConfig<double> config;
    config.position_law = law;
    FlightController<double> near_pi;
    FlightController<double> near_zero;
    ASSERT_EQ(near_pi.configure(config), FlightController<double>::ConfigureResult::kOk);
    ASSERT_EQ(near_zero.configure(config), FlightController<double>::ConfigureResult::kOk);
    double first_torque = 0.0;
    double largest_torque = 0.0;
    for (int k = 0; k < 400; ++k) {
      const RotorCommand<double> a = near_pi.tick(hovering_with_yaw(-kPi + offset), hold_with_yaw(kPi - offset));
      const RotorCommand<double> b = near_zero.tick(hovering_with_yaw(offset), hold_with_yaw(-offset));
      const double torque_a = yaw_torque_N_m(config, a);
      const double torque_b = yaw_torque_N_m(config, b);
      ASSERT_NEAR(torque_a, torque_b, 1e-6) << position_law_name(law) << " tick " << k;
      if (k == 1) first_torque = torque_a;
      largest_torque = std::max(largest_torque, std::abs(torque_a));
    }
    // The short way from -pi + 0.05 to pi - 0.05 is a negative yaw of 0.1 rad.
    EXPECT_LT(first_torque, 0.0) << position_law_name(law);
    // Bound: I_z (w_n^2 0.1 rad) from the command filter's first acceleration, the largest
    // term of a 0.1 rad manoeuvre; the long way round (6.18 rad) would need far more.
    const double bound = config.vehicle.inertia_kg_m2[2] * 40.0 * 40.0 * 2 * offset * 1.05;
    EXPECT_LT(largest_torque, bound) << position_law_name(law);
  }
}

}  // namespace
}  // namespace fc
