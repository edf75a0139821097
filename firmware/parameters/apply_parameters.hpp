// Writes the registry's values into the two configurations the flight application is built
// from. Starts from the flight configuration (FlightControllerConfig::flight()) and the mode
// machine's defaults, so whatever is not a parameter keeps its flight value; with every
// parameter at its default the result is that configuration (to float32 rounding in a double
// build; tests/unit/parameter_registry_test.cpp checks each field).
//
// Not real-time: called once at start-up and after a set, while disarmed (a controller is
// re-configured only on the ground).
#pragma once

#include "firmware/app/flight_controller_config.hpp"
#include "firmware/app/flight_mode_config.hpp"
#include "firmware/parameters/parameter_registry.hpp"

namespace fc::params {

template <typename T>
struct FlightParameters {
  FlightControllerConfig<T> controller;
  app::FlightModeConfig<T> modes;
  /// FlightModeConfig::valid() of the result, rho_inf < rho_0 on every axis and the law code
  /// in its enum: the
  /// pre-arm check "parameters-invalid" refuses an arm when false.
  bool valid = false;
};

template <typename T>
FlightParameters<T> apply_parameters(const ParameterRegistry& r) {
  using Id = ParameterId;
  const auto v = [&r](Id id) { return T(r.number(id)); };
  const auto flag = [&r](Id id) { return r.get(id).integer != 0; };
  FlightParameters<T> out{FlightControllerConfig<T>::flight(), app::FlightModeConfig<T>{}, false};
  FlightControllerConfig<T>& c = out.controller;
  app::FlightModeConfig<T>& m = out.modes;

  const std::int32_t law = r.get(Id::kControllerLaw).integer;
  const bool law_valid = law >= 0 && law <= 3;
  c.position_law = law_valid ? kAllPositionLaws[static_cast<std::size_t>(law)] : PositionLawKind::kPpcNdicHdo;
  c.position_k_p_1_s2 = Vec3<T>(v(Id::kPositionKpX), v(Id::kPositionKpY), v(Id::kPositionKpZ));
  c.position_k_d_1_s = Vec3<T>(v(Id::kPositionKdX), v(Id::kPositionKdY), v(Id::kPositionKdZ));
  c.attitude_k_rate_1_s = Vec3<T>(v(Id::kAttitudeKRateRoll), v(Id::kAttitudeKRatePitch), v(Id::kAttitudeKRateYaw));
  c.attitude_k_angle_1_s2 =
      Vec3<T>(v(Id::kAttitudeKAngleRoll), v(Id::kAttitudeKAnglePitch), v(Id::kAttitudeKAngleYaw));
  c.command_filter.natural_frequency_rad_s = v(Id::kCommandFilterFrequency);
  c.command_filter.damping_ratio = v(Id::kCommandFilterDamping);
  c.hdo_pole_rad_s = v(Id::kHdoPole);
  c.hdo_frequency_rad_s = Vec3<T>(v(Id::kHdoFrequencyX), v(Id::kHdoFrequencyY), v(Id::kHdoFrequencyZ));
  c.hdo_constant_mode = flag(Id::kHdoConstantMode);
  c.eso_l1_1_s = v(Id::kEsoL1);
  c.eso_l2_1_s2 = v(Id::kEsoL2);
  c.hosm_lipschitz_rad_s3 = Vec3<T>(v(Id::kHosmLipschitzRoll), v(Id::kHosmLipschitzPitch), v(Id::kHosmLipschitzYaw));
  const Id rho0[3] = {Id::kEnvelopeRho0X, Id::kEnvelopeRho0Y, Id::kEnvelopeRho0Z};
  const Id rho_inf[3] = {Id::kEnvelopeRhoInfX, Id::kEnvelopeRhoInfY, Id::kEnvelopeRhoInfZ};
  const Id decay[3] = {Id::kEnvelopeDecayX, Id::kEnvelopeDecayY, Id::kEnvelopeDecayZ};
  bool envelope_valid = true;
  for (std::size_t i = 0; i < 3; ++i) {
    c.envelope[i] = PerformanceEnvelopeAxis<T>{v(rho0[i]), v(rho_inf[i]), v(decay[i])};
    // The envelope narrows from rho_0 to rho_inf (Eq. 21): rho_inf >= rho_0 is no envelope.
    envelope_valid = envelope_valid && c.envelope[i].rho_inf_m < c.envelope[i].rho_0_m;
  }
  c.ppc_barrier_lambda_max = v(Id::kPpcBarrierLambdaMax);
  c.tilt_max_rad = v(Id::kTiltMax);
  c.lift_min_over_weight = v(Id::kLiftMinOverWeight);
  c.lift_max_over_weight = v(Id::kLiftMaxOverWeight);
  c.attitude_error_fusion_time_constant_s = v(Id::kAttitudeErrorFusionTimeConstant);
  c.rotor_time_constant_s = v(Id::kRotorTimeConstant);
  c.observer_max_step_s = v(Id::kObserverMaxStep);
  c.max_velocity_jump_m_s = v(Id::kGateMaxVelocityJump);
  c.max_position_jump_m = v(Id::kGateMaxPositionJump);
  c.gate_accept_after = r.get(Id::kGateAcceptAfter).integer;
  c.average_velocity_over_position_period = flag(Id::kAverageVelocity);
  c.bndic_differentiator_time_constant_s = v(Id::kBndicDifferentiatorTimeConstant);
  c.vehicle.mass_kg = v(Id::kVehicleMass);

  // The mode machine's authority numbers are the controller's (FlightModeConfig's comment):
  // one parameter sets both.
  m.vehicle = c.vehicle;
  m.tilt_max_rad = c.tilt_max_rad;
  m.lift_min_over_weight = c.lift_min_over_weight;
  m.lift_max_over_weight = c.lift_max_over_weight;
  m.reference_authority_share = v(Id::kReferenceAuthorityShare);
  m.state_timeout_s = v(Id::kStateTimeout);
  m.link_timeout_s = v(Id::kLinkTimeout);
  m.level_limit_rad = v(Id::kLevelLimit);
  m.still_speed_m_s = v(Id::kStillSpeed);
  m.still_body_rate_rad_s = v(Id::kStillBodyRate);
  m.idle_rotor_speed_rad_s = v(Id::kIdleRotorSpeed);
  m.idle_disarm_after_s = v(Id::kIdleDisarmAfter);
  m.max_takeoff_height_m = v(Id::kMaxTakeoffHeight);
  m.max_goto_distance_m = v(Id::kMaxGotoDistance);
  m.segment_limits.max_speed_m_s = v(Id::kSegmentMaxSpeed);
  m.segment_limits.max_accel_m_s2 = v(Id::kSegmentMaxAccel);
  m.arrival_tolerance_m = v(Id::kArrivalTolerance);
  m.arrival_speed_m_s = v(Id::kArrivalSpeed);
  m.land_speed_m_s = v(Id::kLandSpeed);
  m.land_ramp_s = v(Id::kLandRamp);
  m.touchdown_speed_m_s = v(Id::kTouchdownSpeed);
  m.touchdown_height_m = v(Id::kTouchdownHeight);
  m.ground_contact_margin_m = v(Id::kGroundContactMargin);
  m.touchdown_confirm_s = v(Id::kTouchdownConfirm);
  m.link_hold_s = v(Id::kLinkHold);
  m.descent_lift_start_over_weight = v(Id::kDescentLiftStart);
  m.descent_lift_end_over_weight = v(Id::kDescentLiftEnd);
  m.descent_ramp_s = v(Id::kDescentRamp);
  m.descent_stop_after_s = v(Id::kDescentStopAfter);
  m.state_recovery_s = v(Id::kStateRecovery);

  out.valid = law_valid && envelope_valid && m.valid();
  return out;
}

}  // namespace fc::params
