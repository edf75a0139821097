// The parameter registry: its defaults are the flight configuration's (field by field),
// get/set by name and index, each refusal reason refused and counted, a set while armed
// refused, and the configuration built from it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/parameters/apply_parameters.hpp"

namespace {

using fc::params::ParameterId;
using fc::params::ParameterRegistry;
using fc::params::ParameterType;
using fc::params::ParameterValue;
using fc::params::SetResult;

/// Float32 defaults against the configurations' float values: equal, or 1 ulp apart where the
/// configuration computes the value in float (0.3 pi, 45 pi / 180) and the table in double.
void expect_same_float(float table, float config, const char* what) {
  EXPECT_LE(std::fabs(table - config), std::fabs(config) * std::numeric_limits<float>::epsilon()) << what;
}

TEST(ParameterRegistry, DefaultsBuildTheFlightConfiguration) {
  const ParameterRegistry r;
  const auto p = fc::params::apply_parameters<float>(r);
  const auto flight = fc::FlightControllerConfig<float>::flight();
  const fc::app::FlightModeConfig<float> modes{};
  EXPECT_TRUE(p.valid);
  const auto& c = p.controller;
  EXPECT_EQ(c.position_law, flight.position_law);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    expect_same_float(c.position_k_p_1_s2[i], flight.position_k_p_1_s2[i], "k_p");
    expect_same_float(c.position_k_d_1_s[i], flight.position_k_d_1_s[i], "k_d");
    expect_same_float(c.attitude_k_rate_1_s[i], flight.attitude_k_rate_1_s[i], "k_rate");
    expect_same_float(c.attitude_k_angle_1_s2[i], flight.attitude_k_angle_1_s2[i], "k_angle");
    expect_same_float(c.hdo_frequency_rad_s[i], flight.hdo_frequency_rad_s[i], "hdo frequency");
    expect_same_float(c.hosm_lipschitz_rad_s3[i], flight.hosm_lipschitz_rad_s3[i], "hosm L");
    expect_same_float(c.envelope[k].rho_0_m, flight.envelope[k].rho_0_m, "rho_0");
    expect_same_float(c.envelope[k].rho_inf_m, flight.envelope[k].rho_inf_m, "rho_inf");
    expect_same_float(c.envelope[k].decay_rate_1_s, flight.envelope[k].decay_rate_1_s, "decay");
  }
  expect_same_float(c.command_filter.natural_frequency_rad_s, flight.command_filter.natural_frequency_rad_s, "wn");
  expect_same_float(c.command_filter.damping_ratio, flight.command_filter.damping_ratio, "zeta");
  expect_same_float(c.hdo_pole_rad_s, flight.hdo_pole_rad_s, "hdo pole");
  EXPECT_EQ(c.hdo_constant_mode, flight.hdo_constant_mode);
  expect_same_float(c.eso_l1_1_s, flight.eso_l1_1_s, "eso l1");
  expect_same_float(c.eso_l2_1_s2, flight.eso_l2_1_s2, "eso l2");
  expect_same_float(c.ppc_barrier_lambda_max, flight.ppc_barrier_lambda_max, "lambda max");
  expect_same_float(c.tilt_max_rad, flight.tilt_max_rad, "tilt");
  expect_same_float(c.lift_min_over_weight, flight.lift_min_over_weight, "lift min");
  expect_same_float(c.lift_max_over_weight, flight.lift_max_over_weight, "lift max");
  expect_same_float(c.attitude_error_fusion_time_constant_s, flight.attitude_error_fusion_time_constant_s, "fusion");
  expect_same_float(c.rotor_time_constant_s, flight.rotor_time_constant_s, "rotor tc");
  expect_same_float(c.observer_max_step_s, flight.observer_max_step_s, "max step");
  expect_same_float(c.max_velocity_jump_m_s, flight.max_velocity_jump_m_s, "v gate");
  expect_same_float(c.max_position_jump_m, flight.max_position_jump_m, "p gate");
  EXPECT_EQ(c.gate_accept_after, flight.gate_accept_after);
  EXPECT_EQ(c.average_velocity_over_position_period, flight.average_velocity_over_position_period);
  expect_same_float(c.bndic_differentiator_time_constant_s, flight.bndic_differentiator_time_constant_s, "bndic");
  expect_same_float(c.vehicle.mass_kg, flight.vehicle.mass_kg, "mass");
  // What is not a parameter keeps its flight value.
  EXPECT_EQ(c.ppc_form, flight.ppc_form);
  EXPECT_EQ(c.attitude_rate_source, flight.attitude_rate_source);
  EXPECT_EQ(c.position_divider, flight.position_divider);

  const auto& m = p.modes;
  expect_same_float(m.tilt_max_rad, modes.tilt_max_rad, "fm tilt");
  expect_same_float(m.reference_authority_share, modes.reference_authority_share, "share");
  expect_same_float(m.state_timeout_s, modes.state_timeout_s, "state timeout");
  expect_same_float(m.link_timeout_s, modes.link_timeout_s, "link timeout");
  expect_same_float(m.level_limit_rad, modes.level_limit_rad, "level");
  expect_same_float(m.still_speed_m_s, modes.still_speed_m_s, "still speed");
  expect_same_float(m.still_body_rate_rad_s, modes.still_body_rate_rad_s, "still rate");
  expect_same_float(m.idle_rotor_speed_rad_s, modes.idle_rotor_speed_rad_s, "idle");
  expect_same_float(m.idle_disarm_after_s, modes.idle_disarm_after_s, "idle disarm");
  expect_same_float(m.max_takeoff_height_m, modes.max_takeoff_height_m, "takeoff height");
  expect_same_float(m.max_goto_distance_m, modes.max_goto_distance_m, "goto distance");
  expect_same_float(m.segment_limits.max_speed_m_s, modes.segment_limits.max_speed_m_s, "segment v");
  expect_same_float(m.segment_limits.max_accel_m_s2, modes.segment_limits.max_accel_m_s2, "segment a");
  expect_same_float(m.arrival_tolerance_m, modes.arrival_tolerance_m, "arrival tol");
  expect_same_float(m.arrival_speed_m_s, modes.arrival_speed_m_s, "arrival v");
  expect_same_float(m.land_speed_m_s, modes.land_speed_m_s, "land v");
  expect_same_float(m.land_ramp_s, modes.land_ramp_s, "land ramp");
  expect_same_float(m.touchdown_speed_m_s, modes.touchdown_speed_m_s, "td v");
  expect_same_float(m.touchdown_height_m, modes.touchdown_height_m, "td h");
  expect_same_float(m.ground_contact_margin_m, modes.ground_contact_margin_m, "contact");
  expect_same_float(m.touchdown_confirm_s, modes.touchdown_confirm_s, "td confirm");
  expect_same_float(m.link_hold_s, modes.link_hold_s, "hold");
  expect_same_float(m.descent_lift_start_over_weight, modes.descent_lift_start_over_weight, "lift start");
  expect_same_float(m.descent_lift_end_over_weight, modes.descent_lift_end_over_weight, "lift end");
  expect_same_float(m.descent_ramp_s, modes.descent_ramp_s, "ramp");
  expect_same_float(m.descent_stop_after_s, modes.descent_stop_after_s, "stop");
  expect_same_float(m.state_recovery_s, modes.state_recovery_s, "recovery");
}

TEST(ParameterRegistry, GetAndSetByNameAndByIndexAgree) {
  ParameterRegistry r;
  const auto index = ParameterRegistry::find("ctl.hdo.pole_rad_s");
  ASSERT_TRUE(index.has_value());
  EXPECT_EQ(*index, static_cast<std::size_t>(ParameterId::kHdoPole));
  EXPECT_EQ(r.set("ctl.hdo.pole_rad_s", ParameterValue::of_real(8.0F)), SetResult::kOk);
  EXPECT_EQ(r.get(*index).real, 8.0F);
  EXPECT_EQ(r.set(*index, ParameterValue::of_real(7.0F)), SetResult::kOk);
  EXPECT_EQ(r.get(ParameterId::kHdoPole).real, 7.0F);
  EXPECT_EQ(fc::params::apply_parameters<double>(r).controller.hdo_pole_rad_s, 7.0);
  EXPECT_EQ(r.counters().count(SetResult::kOk), 2U);
}

TEST(ParameterRegistry, EachRefusalIsRefusedCountedAndChangesNothing) {
  ParameterRegistry r;
  const auto before = r.words();
  EXPECT_EQ(r.set("no.such.parameter", ParameterValue::of_real(1.0F)), SetResult::kUnknownParameter);
  EXPECT_EQ(r.set(ParameterRegistry::size(), ParameterValue::of_real(1.0F)), SetResult::kUnknownParameter);
  EXPECT_EQ(r.set(ParameterId::kHdoPole, ParameterValue::of_integer(8)), SetResult::kWrongType);
  EXPECT_EQ(r.set(ParameterId::kGateAcceptAfter, ParameterValue::of_real(3.0F)), SetResult::kWrongType);
  EXPECT_EQ(r.set(ParameterId::kHdoConstantMode, ParameterValue::of_integer(1)), SetResult::kWrongType);
  EXPECT_EQ(r.set(ParameterId::kHdoPole, ParameterValue::of_real(100.5F)), SetResult::kOutOfRange);
  EXPECT_EQ(r.set(ParameterId::kHdoPole, ParameterValue::of_real(0.05F)), SetResult::kOutOfRange);
  EXPECT_EQ(r.set(ParameterId::kHdoPole, ParameterValue::of_real(std::numeric_limits<float>::quiet_NaN())),
            SetResult::kOutOfRange);
  EXPECT_EQ(r.set(ParameterId::kHdoPole, ParameterValue::of_real(std::numeric_limits<float>::infinity())),
            SetResult::kOutOfRange);
  EXPECT_EQ(r.set(ParameterId::kControllerLaw, ParameterValue::of_integer(4)), SetResult::kOutOfRange);
  EXPECT_EQ(r.set(ParameterId::kHdoConstantMode, ParameterValue{ParameterType::kBoolean, 2, 0.0F}),
            SetResult::kOutOfRange);
  EXPECT_EQ(r.words(), before);
  EXPECT_EQ(r.counters().count(SetResult::kUnknownParameter), 2U);
  EXPECT_EQ(r.counters().count(SetResult::kWrongType), 3U);
  EXPECT_EQ(r.counters().count(SetResult::kOutOfRange), 6U);
  EXPECT_EQ(r.counters().count(SetResult::kOk), 0U);
  EXPECT_EQ(r.counters().refused(), 11U);
}

TEST(ParameterRegistry, ASetWhileArmedIsRefusedAndAcceptedOnceDisarmed) {
  bool armed = true;
  ParameterRegistry r([](const void* ctx) { return *static_cast<const bool*>(ctx); }, &armed);
  EXPECT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(20.0F)), SetResult::kArmed);
  EXPECT_EQ(r.get(ParameterId::kLinkHold).real, 10.0F);
  EXPECT_EQ(r.counters().count(SetResult::kArmed), 1U);
  armed = false;
  EXPECT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(20.0F)), SetResult::kOk);
  EXPECT_EQ(r.get(ParameterId::kLinkHold).real, 20.0F);
}

TEST(ParameterRegistry, RangeEndsAreAcceptedInFloat) {
  ParameterRegistry r;
  for (std::size_t i = 0; i < ParameterRegistry::size(); ++i) {
    const auto* d = ParameterRegistry::descriptor(i);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(r.set(i, ParameterRegistry::from_number(d->type, d->min_value)), SetResult::kOk) << d->name;
    EXPECT_EQ(r.set(i, ParameterRegistry::from_number(d->type, d->max_value)), SetResult::kOk) << d->name;
    EXPECT_EQ(r.set(i, ParameterRegistry::default_value(i)), SetResult::kOk) << d->name;
  }
  EXPECT_EQ(ParameterRegistry::descriptor(ParameterRegistry::size()), nullptr);
}

TEST(ParameterRegistry, CrossParameterRulesMakeTheConfigurationInvalidNotTheSet) {
  ParameterRegistry r;
  // Descent lift must fall: end above start is in each one's range but invalid together.
  EXPECT_EQ(r.set(ParameterId::kDescentLiftStart, ParameterValue::of_real(0.8F)), SetResult::kOk);
  EXPECT_FALSE(fc::params::apply_parameters<float>(r).valid);
  EXPECT_EQ(r.set(ParameterId::kDescentLiftEnd, ParameterValue::of_real(0.7F)), SetResult::kOk);
  EXPECT_TRUE(fc::params::apply_parameters<float>(r).valid);
  // An envelope that does not narrow.
  EXPECT_EQ(r.set(ParameterId::kEnvelopeRho0X, ParameterValue::of_real(0.5F)), SetResult::kOk);
  EXPECT_EQ(r.set(ParameterId::kEnvelopeRhoInfX, ParameterValue::of_real(0.6F)), SetResult::kOk);
  EXPECT_FALSE(fc::params::apply_parameters<float>(r).valid);
}

TEST(ParameterRegistry, StoredWordsOutsideTheirRangeAreReplacedByDefaults) {
  ParameterRegistry r;
  auto words = r.words();
  words[static_cast<std::size_t>(ParameterId::kHdoPole)] = std::bit_cast<std::uint32_t>(5000.0F);
  words[static_cast<std::size_t>(ParameterId::kLinkHold)] = std::bit_cast<std::uint32_t>(42.0F);
  r.load_words(words);
  EXPECT_EQ(r.get(ParameterId::kHdoPole).real, 6.0F);
  EXPECT_EQ(r.get(ParameterId::kLinkHold).real, 42.0F);
  EXPECT_EQ(r.counters().load_values_replaced, 1U);
}

}  // namespace
