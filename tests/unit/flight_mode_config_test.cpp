// FlightModeConfig::valid(), term by term: every field the header's contract names is refused
// alone when it is not finite or leaves its interval (and FlightModeMachine::configure then
// keeps the configuration it had), and the defaults pass.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "firmware/app/flight_mode_machine.hpp"

namespace fc::app {
namespace {

template <typename T>
class FlightModeConfigTerms : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightModeConfigTerms, Scalars);

template <typename T>
using Field = T& (*)(FlightModeConfig<T>&);

/// A field that must be finite and > 0 (`pos` in valid()).
template <typename T>
struct PositiveField {
  const char* name;
  Field<T> get;
};

template <typename T>
std::array<PositiveField<T>, 32> positive_fields() {
  using C = FlightModeConfig<T>;
  return {{
      {"state_timeout_s", [](C& c) -> T& { return c.state_timeout_s; }},
      {"link_timeout_s", [](C& c) -> T& { return c.link_timeout_s; }},
      {"idle_disarm_after_s", [](C& c) -> T& { return c.idle_disarm_after_s; }},
      {"land_ramp_s", [](C& c) -> T& { return c.land_ramp_s; }},
      {"touchdown_confirm_s", [](C& c) -> T& { return c.touchdown_confirm_s; }},
      {"link_hold_s", [](C& c) -> T& { return c.link_hold_s; }},
      {"descent_ramp_s", [](C& c) -> T& { return c.descent_ramp_s; }},
      {"descent_stop_after_s", [](C& c) -> T& { return c.descent_stop_after_s; }},
      {"state_recovery_s", [](C& c) -> T& { return c.state_recovery_s; }},
      {"brake_min_duration_s", [](C& c) -> T& { return c.brake_min_duration_s; }},
      {"pose_loss_timeout_s", [](C& c) -> T& { return c.pose_loss_timeout_s; }},
      {"pose_loss_descent_max_s", [](C& c) -> T& { return c.pose_loss_descent_max_s; }},
      {"lift_min_over_weight", [](C& c) -> T& { return c.lift_min_over_weight; }},
      {"level_limit_rad", [](C& c) -> T& { return c.level_limit_rad; }},
      {"still_speed_m_s", [](C& c) -> T& { return c.still_speed_m_s; }},
      {"still_body_rate_rad_s", [](C& c) -> T& { return c.still_body_rate_rad_s; }},
      {"max_takeoff_height_m", [](C& c) -> T& { return c.max_takeoff_height_m; }},
      {"max_goto_distance_m", [](C& c) -> T& { return c.max_goto_distance_m; }},
      {"segment_limits.max_speed_m_s", [](C& c) -> T& { return c.segment_limits.max_speed_m_s; }},
      {"segment_limits.max_accel_m_s2", [](C& c) -> T& { return c.segment_limits.max_accel_m_s2; }},
      {"arrival_tolerance_m", [](C& c) -> T& { return c.arrival_tolerance_m; }},
      {"arrival_speed_m_s", [](C& c) -> T& { return c.arrival_speed_m_s; }},
      {"land_speed_m_s", [](C& c) -> T& { return c.land_speed_m_s; }},
      {"touchdown_speed_m_s", [](C& c) -> T& { return c.touchdown_speed_m_s; }},
      {"touchdown_height_m", [](C& c) -> T& { return c.touchdown_height_m; }},
      {"ground_contact_margin_m", [](C& c) -> T& { return c.ground_contact_margin_m; }},
      {"pose_loss_descent_speed_m_s", [](C& c) -> T& { return c.pose_loss_descent_speed_m_s; }},
      {"pose_loss_speed_gain_1_s", [](C& c) -> T& { return c.pose_loss_speed_gain_1_s; }},
      {"vehicle.mass_kg", [](C& c) -> T& { return c.vehicle.mass_kg; }},
      {"vehicle.gravity_m_s2", [](C& c) -> T& { return c.vehicle.gravity_m_s2; }},
      {"vehicle.lift_coeff_N_s2", [](C& c) -> T& { return c.vehicle.lift_coeff_N_s2; }},
      {"vehicle.rotor_speed_max_rad_s", [](C& c) -> T& { return c.vehicle.rotor_speed_max_rad_s; }},
  }};
}

/// A field that must be finite and inside [lo, hi] (`in` in valid()); the bounds are read
/// from the default configuration, as valid() reads them.
template <typename T>
struct IntervalField {
  const char* name;
  Field<T> get;
  T lo;
  T hi;
};

template <typename T>
std::array<IntervalField<T>, 10> interval_fields() {
  using C = FlightModeConfig<T>;
  const C d{};
  return {{
      {"tilt_max_rad", [](C& c) -> T& { return c.tilt_max_rad; }, T(0.01), T(1.4)},
      {"reference_authority_share", [](C& c) -> T& { return c.reference_authority_share; }, T(0.01), T(1)},
      {"idle_rotor_speed_rad_s", [](C& c) -> T& { return c.idle_rotor_speed_rad_s; }, T(0),
       d.vehicle.rotor_speed_max_rad_s},
      {"pose_loss_speed_integral_gain_1_s2", [](C& c) -> T& { return c.pose_loss_speed_integral_gain_1_s2; }, T(0),
       T(100)},
      {"pose_loss_integral_limit_m_s2", [](C& c) -> T& { return c.pose_loss_integral_limit_m_s2; }, T(0),
       d.vehicle.gravity_m_s2},
      {"pose_loss_horizontal_gain_1_s", [](C& c) -> T& { return c.pose_loss_horizontal_gain_1_s; }, T(0), T(100)},
      {"pose_loss_horizontal_integral_gain_1_s2",
       [](C& c) -> T& { return c.pose_loss_horizontal_integral_gain_1_s2; }, T(0), T(100)},
      {"pose_loss_tilt_max_rad", [](C& c) -> T& { return c.pose_loss_tilt_max_rad; }, T(0), d.tilt_max_rad},
      {"descent_lift_end_over_weight", [](C& c) -> T& { return c.descent_lift_end_over_weight; },
       d.lift_min_over_weight, T(1)},
      {"descent_lift_start_over_weight", [](C& c) -> T& { return c.descent_lift_start_over_weight; },
       d.descent_lift_end_over_weight, T(1)},
  }};
}

/// valid() false, and a machine configured with the defaults refuses `bad` and keeps its
/// configuration (the field still reads the default).
template <typename T>
void expect_refused(const FlightModeConfig<T>& bad, Field<T> get, const char* what) {
  EXPECT_FALSE(bad.valid()) << what;
  FlightModeMachine<T> machine;
  ASSERT_TRUE(machine.configure(FlightModeConfig<T>{}));
  EXPECT_FALSE(machine.configure(bad)) << what;
  FlightModeConfig<T> kept = machine.config();
  FlightModeConfig<T> defaults{};
  EXPECT_EQ(get(kept), get(defaults)) << what;
  EXPECT_TRUE(kept.valid()) << what;
}

TYPED_TEST(FlightModeConfigTerms, DefaultsAreValid) {
  using T = TypeParam;
  EXPECT_TRUE(FlightModeConfig<T>{}.valid());
}

TYPED_TEST(FlightModeConfigTerms, EachPositiveFieldIsRefusedWhenNotFiniteZeroOrNegative) {
  using T = TypeParam;
  for (const PositiveField<T>& f : positive_fields<T>()) {
    for (const T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(), T(0), T(-1)}) {
      FlightModeConfig<T> c;
      f.get(c) = bad;
      expect_refused(c, f.get, f.name);
    }
  }
}

TYPED_TEST(FlightModeConfigTerms, EachIntervalFieldIsRefusedOutsideItsIntervalAndAcceptedAtItsEnds) {
  using T = TypeParam;
  for (const IntervalField<T>& f : interval_fields<T>()) {
    const T below = f.lo - (f.lo == T(0) ? T(1e-3) : f.lo * T(1e-3));
    const T above = f.hi + f.hi * T(1e-3);
    for (const T bad : {std::numeric_limits<T>::quiet_NaN(), below, above}) {
      FlightModeConfig<T> c;
      f.get(c) = bad;
      expect_refused(c, f.get, f.name);
    }
  }
  // The ends themselves are inside (closed intervals), for the fields whose end leaves every
  // other term true.
  FlightModeConfig<T> c;
  c.pose_loss_speed_integral_gain_1_s2 = T(100);
  c.pose_loss_horizontal_gain_1_s = T(0);
  c.descent_lift_start_over_weight = T(1);
  c.idle_rotor_speed_rad_s = c.vehicle.rotor_speed_max_rad_s;
  EXPECT_TRUE(c.valid());
}

TYPED_TEST(FlightModeConfigTerms, CrossFieldOrderingsAreRefused) {
  using T = TypeParam;
  using C = FlightModeConfig<T>;
  {
    C c;  // a descent ramp longer than the descent itself
    c.descent_ramp_s = c.descent_stop_after_s + T(1);
    expect_refused<T>(c, [](C& x) -> T& { return x.descent_ramp_s; }, "descent_ramp_s > descent_stop_after_s");
  }
  {
    C c;  // the lift floor at the weight: the vehicle could not descend
    c.lift_min_over_weight = T(1);
    expect_refused<T>(c, [](C& x) -> T& { return x.lift_min_over_weight; }, "lift_min_over_weight = 1");
  }
  {
    C c;  // the lift ceiling at the weight: the vehicle could not climb
    c.lift_max_over_weight = T(1);
    expect_refused<T>(c, [](C& x) -> T& { return x.lift_max_over_weight; }, "lift_max_over_weight = 1");
  }
  {
    C c;
    c.lift_max_over_weight = std::numeric_limits<T>::infinity();
    expect_refused<T>(c, [](C& x) -> T& { return x.lift_max_over_weight; }, "lift_max_over_weight = inf");
  }
  {
    C c;  // the descent's end lift under the configured floor
    c.lift_min_over_weight = T(0.92);
    expect_refused<T>(c, [](C& x) -> T& { return x.lift_min_over_weight; }, "descent end under lift_min");
  }
  {
    C c;  // a pose-loss tilt above the configured tilt limit
    c.tilt_max_rad = T(0.3);
    expect_refused<T>(c, [](C& x) -> T& { return x.tilt_max_rad; }, "pose_loss_tilt_max_rad > tilt_max_rad");
  }
}

}  // namespace
}  // namespace fc::app
