// Definitions of FlightModeMachine's members (a template: they live in a header).
#pragma once

namespace fc::app {

namespace mode_detail {
template <typename T>
Vec3<T> vec(const std::array<T, 3>& a) {
  return Vec3<T>(a[0], a[1], a[2]);
}
inline std::uint64_t age_us(std::uint64_t then_us, std::uint64_t now_us) {
  // A receive time after now (stamped by a preempting interrupt) is age 0.
  return now_us > then_us ? now_us - then_us : 0U;
}
template <typename T>
T us_to_s(std::uint64_t us) {
  return static_cast<T>(us) * T(1e-6);
}
}  // namespace mode_detail

template <typename T>
typename FlightModeMachine<T>::Facts FlightModeMachine<T>::facts(const FlightModeInputs<T>& in) const {
  using mode_detail::age_us;
  Facts f;
  f.state_fresh = in.has_state && age_us(in.state_time_us, in.now_us) <= state_timeout_us_;
  f.state_ok = f.state_fresh && detail::plausible_state(in.state);
  f.link_ok = in.has_link && age_us(in.link_time_us, in.now_us) <= link_timeout_us_;
  f.position_ok = f.state_ok && in.position_dead_reckoned_us <= pose_loss_timeout_us_;
  return f;
}

template <typename T>
T FlightModeMachine<T>::seconds_since(std::uint64_t since_us, std::uint64_t now_us) const {
  return now_us < since_us ? T(0) : mode_detail::us_to_s<T>(now_us - since_us);
}

template <typename T>
void FlightModeMachine<T>::enter(FlightMode mode, std::uint64_t now_us) {
  // A stop runs on only through the modes that hold or land from where it ends.
  if (mode != FlightMode::kHover && mode != FlightMode::kFailsafeHold && mode != FlightMode::kLand) braking_ = false;
  mode_ = mode;
  mode_since_us_ = now_us;
  touchdown_holding_ = false;
  recovery_holding_ = false;
  descent_attitude_held_ = false;
  ++counters_.mode_entries[static_cast<std::size_t>(mode)];
}

template <typename T>
void FlightModeMachine<T>::auto_transition(AutoTransition cause, FlightMode to, std::uint64_t now_us) {
  ++counters_.auto_transitions[static_cast<std::size_t>(cause)];
  enter(to, now_us);
}

template <typename T>
CommandResult FlightModeMachine<T>::pre_arm_check(const FlightModeInputs<T>& in) const {
  const Facts f = facts(in);
  const VehicleState<T>& s = in.state;
  if (!f.state_fresh) return CommandResult::kStateStale;
  if (!f.state_ok) return CommandResult::kStateImplausible;
  if (!f.position_ok) return CommandResult::kStateStale;  // dead-reckoned too long: no position to fly on
  if (math::abs(s.euler_rad[0]) > config_.level_limit_rad || math::abs(s.euler_rad[1]) > config_.level_limit_rad) {
    return CommandResult::kNotLevel;
  }
  if (mode_detail::vec(s.velocity_m_s).norm() > config_.still_speed_m_s ||
      mode_detail::vec(s.body_rate_rad_s).norm() > config_.still_body_rate_rad_s) {
    return CommandResult::kNotStill;
  }
  if (in.health.fault_record_unread) return CommandResult::kFaultRecordUnread;
  if (!in.health.crystal_running) return CommandResult::kCrystalNotRunning;
  if (in.health.watchdog_reset_unacknowledged) return CommandResult::kWatchdogResetUnacknowledged;
  if (!configured_ || !in.health.parameters_valid) return CommandResult::kParametersInvalid;
  if (!in.health.escs_reporting) return CommandResult::kEscsNotReporting;
  if (!in.health.esc_errors_steady) return CommandResult::kEscErrorsRising;
  return CommandResult::kAccepted;
}

template <typename T>
bool FlightModeMachine<T>::settled_at_hover(const VehicleState<T>& s) const {
  return (mode_detail::vec(s.position_m) - hover_point_m_).norm() <= config_.arrival_tolerance_m &&
         mode_detail::vec(s.velocity_m_s).norm() <= config_.arrival_speed_m_s;
}

template <typename T>
bool FlightModeMachine<T>::touchdown_now(const VehicleState<T>& s, const PositionReference<T>& ref) const {
  const T z_m = s.position_m[2];
  if (!(math::abs(s.velocity_m_s[2]) < config_.touchdown_speed_m_s)) return false;
  const bool at_ground_height = z_m >= ground_point_m_.z() - config_.touchdown_height_m;
  const bool held_up = ref.position_m.z() - z_m > config_.ground_contact_margin_m;
  return at_ground_height || held_up;
}

template <typename T>
void FlightModeMachine<T>::start_hover(const Vec3<T>& point_m, T yaw_rad) {
  hover_point_m_ = point_m;
  hover_yaw_rad_ = yaw_rad;
}

template <typename T>
void FlightModeMachine<T>::start_land(const Vec3<T>& from_m, T yaw_rad) {
  land_start_m_ = from_m;
  land_yaw_rad_ = yaw_rad;
}

template <typename T>
PositionReference<T> FlightModeMachine<T>::land_reference(T elapsed_s) const {
  // A straight descent at land_speed_m_s, reached from rest through the start ramp.
  const WarpedTime<T> warp = start_ramp_warp(elapsed_s, config_.land_ramp_s);
  PathPoint<T> point;
  point.offset_m = Vec3<T>(T(0), T(0), config_.land_speed_m_s * warp.tau_s);
  point.d_dtau_m_s = Vec3<T>(T(0), T(0), config_.land_speed_m_s);
  return compose_warped(land_start_m_, land_yaw_rad_, point, warp);
}

template <typename T>
Vec3<T> FlightModeMachine<T>::begin_brake(std::uint64_t now_us) {
  brake_ = BrakingOffset<T>::from(last_reference_.velocity_m_s, last_reference_.accel_m_s2,
                                  config_.segment_limits.max_accel_m_s2, config_.brake_min_duration_s);
  brake_since_us_ = now_us;
  braking_ = true;
  return last_reference_.position_m + brake_.final_offset_m();
}

template <typename T>
PositionReference<T> FlightModeMachine<T>::with_brake(PositionReference<T> base, std::uint64_t now_us) const {
  if (!braking_) return base;
  const PositionReference<T> b = brake_.at(seconds_since(brake_since_us_, now_us));
  base.position_m += b.position_m - brake_.final_offset_m();
  base.velocity_m_s += b.velocity_m_s;
  base.accel_m_s2 += b.accel_m_s2;
  return base;
}

template <typename T>
CommandResult FlightModeMachine<T>::start_segment(const Vec3<T>& from_m, const Vec3<T>& to_m, T yaw_rad) {
  ReferenceParams& params = params_scratch_;
  params = shapes_;
  params.kind = ReferenceKind::kWaypoints;
  params.start_position_m = from_m;
  params.start_yaw_rad = yaw_rad;
  params.waypoints.count = 0;  // one segment: from_m to to_m
  params.waypoints.add(to_m - from_m);
  params.waypoint_limits = config_.segment_limits;
  const CommandResult admitted = admit_reference(params, config_, reference_, candidate_scratch_);
  if (admitted != CommandResult::kAccepted) return admitted;
  reference_has_end_ = true;
  return CommandResult::kAccepted;
}

template <typename T>
void FlightModeMachine<T>::apply_conditions(const FlightModeInputs<T>& in, const Facts& f) {
  const std::uint64_t now = in.now_us;
  const T elapsed_s = seconds_since(mode_since_us_, now);
  switch (mode_) {
    case FlightMode::kDisarmed:
      return;
    case FlightMode::kArmed:
      if (!f.state_ok) return auto_transition(AutoTransition::kStateLost, FlightMode::kDisarmed, now);
      if (!f.position_ok) return auto_transition(AutoTransition::kPoseLost, FlightMode::kDisarmed, now);
      if (!f.link_ok) return auto_transition(AutoTransition::kLinkLost, FlightMode::kDisarmed, now);
      if (elapsed_s >= config_.idle_disarm_after_s) {
        return auto_transition(AutoTransition::kIdleTimeout, FlightMode::kDisarmed, now);
      }
      return;
    case FlightMode::kFailsafeDescent: {
      if (descent_attitude_held_) {
        if (!f.state_ok) {
          // The IMU is lost too: no attitude any more; the open-loop descent from now on.
          descent_attitude_held_ = false;
          mode_since_us_ = now;
          recovery_holding_ = false;
          return;
        }
        if (pose_loss_descent_.touchdown_confirmed(config_)) {
          return auto_transition(AutoTransition::kTouchdown, FlightMode::kDisarmed, now);
        }
        if (elapsed_s >= config_.pose_loss_descent_max_s) {
          return auto_transition(AutoTransition::kDescentComplete, FlightMode::kDisarmed, now);
        }
      } else if (elapsed_s >= config_.descent_stop_after_s) {
        return auto_transition(AutoTransition::kDescentComplete, FlightMode::kDisarmed, now);
      }
      if (!f.position_ok) {  // (position_ok implies state_ok)
        recovery_holding_ = false;
        return;
      }
      if (!recovery_holding_) {
        recovery_holding_ = true;
        recovery_since_us_ = now;
      }
      if (seconds_since(recovery_since_us_, now) >= config_.state_recovery_s) {
        // Closed loop again from where the vehicle is, with a fresh controller.
        start_land(mode_detail::vec(in.state.position_m), in.state.euler_rad[2]);
        start_flight_pending_ = true;
        auto_transition(AutoTransition::kStateRecovered, FlightMode::kLand, now);
      }
      return;
    }
    default:
      break;
  }
  // Every closed-loop mode: the state first.
  if (!f.state_ok) return auto_transition(AutoTransition::kStateLost, FlightMode::kFailsafeDescent, now);
  if (!f.position_ok) {
    // Attitude and velocity still come from the IMU: level, null the velocity, descend.
    auto_transition(AutoTransition::kPoseLost, FlightMode::kFailsafeDescent, now);
    pose_loss_descent_.start(in.state.euler_rad[2]);
    descent_attitude_held_ = true;
    return;
  }
  const bool flying_a_reference = mode_ == FlightMode::kTakeoff || mode_ == FlightMode::kTrajectory;
  if (!f.link_ok && (flying_a_reference || mode_ == FlightMode::kHover)) {
    if (flying_a_reference) start_hover(begin_brake(now), last_reference_.yaw_rad);
    return auto_transition(AutoTransition::kLinkLost, FlightMode::kFailsafeHold, now);
  }
  switch (mode_) {
    case FlightMode::kTakeoff: {
      const Vec3<T> target_m = reference_.params().start_position_m + reference_.params().waypoints.offsets_m[0];
      const bool arrived = (mode_detail::vec(in.state.position_m) - target_m).norm() <= config_.arrival_tolerance_m &&
                           mode_detail::vec(in.state.velocity_m_s).norm() <= config_.arrival_speed_m_s;
      if (elapsed_s >= reference_.waypoint_path().total_duration_s() && arrived) {
        start_hover(target_m, reference_.params().start_yaw_rad);
        auto_transition(AutoTransition::kTakeoffComplete, FlightMode::kHover, now);
      }
      return;
    }
    case FlightMode::kTrajectory:
      if (reference_has_end_ && elapsed_s >= reference_.waypoint_path().total_duration_s()) {
        const PositionReference<T> end = reference_.sample(reference_.waypoint_path().total_duration_s());
        start_hover(end.position_m, end.yaw_rad);
        auto_transition(AutoTransition::kPathComplete, FlightMode::kHover, now);
      }
      return;
    case FlightMode::kFailsafeHold:
      if (f.link_ok) return auto_transition(AutoTransition::kLinkRegained, FlightMode::kHover, now);
      if (elapsed_s >= config_.link_hold_s) {
        start_land(hover_point_m_, hover_yaw_rad_);
        auto_transition(AutoTransition::kHoldTimeout, FlightMode::kLand, now);
      }
      return;
    case FlightMode::kLand: {
      if (!touchdown_now(in.state, with_brake(land_reference(elapsed_s), now))) {
        touchdown_holding_ = false;
        return;
      }
      if (!touchdown_holding_) {
        touchdown_holding_ = true;
        touchdown_since_us_ = now;
      }
      if (seconds_since(touchdown_since_us_, now) >= config_.touchdown_confirm_s) {
        auto_transition(AutoTransition::kTouchdown, FlightMode::kDisarmed, now);
      }
      return;
    }
    default:
      return;
  }
}

template <typename T>
CommandResult FlightModeMachine<T>::apply_command(const FlightModeInputs<T>& in) {
  const FlightCommand<T>& c = in.command;
  const std::uint64_t now = in.now_us;
  switch (c.kind) {
    case CommandKind::kNone:
      return CommandResult::kNoCommand;
    case CommandKind::kKill:  // handled in update() before the conditions; not reached
      return CommandResult::kAccepted;
    case CommandKind::kArm: {
      if (mode_ != FlightMode::kDisarmed) return CommandResult::kWrongMode;
      const CommandResult checked = pre_arm_check(in);
      if (checked != CommandResult::kAccepted) return checked;
      ground_point_m_ = mode_detail::vec(in.state.position_m);
      ground_yaw_rad_ = in.state.euler_rad[2];
      ++counters_.arms;
      enter(FlightMode::kArmed, now);
      return CommandResult::kAccepted;
    }
    case CommandKind::kDisarm:
      if (mode_ != FlightMode::kArmed) return CommandResult::kWrongMode;
      enter(FlightMode::kDisarmed, now);
      return CommandResult::kAccepted;
    case CommandKind::kTakeoff: {
      if (mode_ != FlightMode::kArmed) return CommandResult::kWrongMode;
      if (!(math::is_finite(c.height_m) && c.height_m > T(0) && c.height_m <= config_.max_takeoff_height_m)) {
        return CommandResult::kBadArgument;
      }
      const Vec3<T> target_m = ground_point_m_ + Vec3<T>(T(0), T(0), -c.height_m);
      const CommandResult started = start_segment(ground_point_m_, target_m, ground_yaw_rad_);
      if (started != CommandResult::kAccepted) return started;
      start_flight_pending_ = true;
      enter(FlightMode::kTakeoff, now);
      return CommandResult::kAccepted;
    }
    case CommandKind::kHold:
      switch (mode_) {
        case FlightMode::kTakeoff:
        case FlightMode::kTrajectory:
        case FlightMode::kLand:
          start_hover(begin_brake(now), last_reference_.yaw_rad);
          [[fallthrough]];
        case FlightMode::kHover:
        case FlightMode::kFailsafeHold:
          enter(FlightMode::kHover, now);
          return CommandResult::kAccepted;
        default:
          return CommandResult::kWrongMode;
      }
    case CommandKind::kGoTo: {
      if (mode_ != FlightMode::kHover) return CommandResult::kWrongMode;
      if (!c.position_m.allFinite() || (c.position_m - hover_point_m_).norm() > config_.max_goto_distance_m) {
        return CommandResult::kBadArgument;
      }
      if (braking_ || !settled_at_hover(in.state)) return CommandResult::kNotSettled;
      const CommandResult started = start_segment(hover_point_m_, c.position_m, hover_yaw_rad_);
      if (started != CommandResult::kAccepted) return started;
      enter(FlightMode::kTrajectory, now);
      return CommandResult::kAccepted;
    }
    case CommandKind::kStartReference: {
      if (mode_ != FlightMode::kHover) return CommandResult::kWrongMode;
      if (reference_kind_name(c.reference) == "unknown") return CommandResult::kBadArgument;
      if (braking_ || !settled_at_hover(in.state)) return CommandResult::kNotSettled;
      if (c.reference == ReferenceKind::kHover) return CommandResult::kAccepted;  // already holding it
      ReferenceParams& params = params_scratch_;
      params = shapes_;
      params.kind = c.reference;
      params.start_position_m = hover_point_m_;
      params.start_yaw_rad = hover_yaw_rad_;
      const CommandResult admitted = admit_reference(params, config_, reference_, candidate_scratch_);
      if (admitted != CommandResult::kAccepted) return admitted;
      reference_has_end_ = c.reference == ReferenceKind::kWaypoints;
      enter(FlightMode::kTrajectory, now);
      return CommandResult::kAccepted;
    }
    case CommandKind::kLand:
      switch (mode_) {
        case FlightMode::kTakeoff:
        case FlightMode::kTrajectory:
          start_land(begin_brake(now), last_reference_.yaw_rad);
          break;
        case FlightMode::kHover:
        case FlightMode::kFailsafeHold:
          start_land(hover_point_m_, hover_yaw_rad_);
          break;
        default:
          return CommandResult::kWrongMode;
      }
      enter(FlightMode::kLand, now);
      return CommandResult::kAccepted;
    case CommandKind::kAcknowledgeBootFaults:
      // Disarmed only (rotors stopped; after a kill in the air that includes a falling
      // vehicle): an acknowledge moves nothing, and the arm after it still needs every
      // pre-arm check, level and still included.
      if (mode_ != FlightMode::kDisarmed) return CommandResult::kWrongMode;
      ++counters_.boot_fault_acknowledges;
      return CommandResult::kAccepted;
  }
  return CommandResult::kUnknownCommand;
}

template <typename T>
FlightModeOutput<T> FlightModeMachine<T>::output(const FlightModeInputs<T>& in) {
  FlightModeOutput<T> out;
  out.mode = mode_;
  const T elapsed_s = seconds_since(mode_since_us_, in.now_us);
  if (braking_ && !(seconds_since(brake_since_us_, in.now_us) < brake_.duration_s())) braking_ = false;  // stopped
  switch (mode_) {
    case FlightMode::kDisarmed:
      out.drive = RotorDrive::kStopped;
      break;
    case FlightMode::kArmed:
      out.drive = RotorDrive::kIdle;
      out.rotor_command.rotor_speed_rad_s.fill(config_.idle_rotor_speed_rad_s);
      break;
    case FlightMode::kTakeoff:
    case FlightMode::kTrajectory:
      out.drive = RotorDrive::kClosedLoop;
      out.reference = reference_.sample(elapsed_s);
      break;
    case FlightMode::kHover:
    case FlightMode::kFailsafeHold:
      out.drive = RotorDrive::kClosedLoop;
      out.reference.position_m = hover_point_m_;
      out.reference.yaw_rad = hover_yaw_rad_;
      out.reference = with_brake(out.reference, in.now_us);
      break;
    case FlightMode::kLand:
      out.drive = RotorDrive::kClosedLoop;
      out.reference = with_brake(land_reference(elapsed_s), in.now_us);
      break;
    case FlightMode::kFailsafeDescent:
      if (descent_attitude_held_) {
        out.drive = RotorDrive::kAttitudeHeld;
        out.attitude_setpoint = pose_loss_descent_.update(config_, in.state, seconds_since(last_update_us_, in.now_us));
        out.yaw_reference_rad = pose_loss_descent_.yaw_rad();
        break;
      }
      out.drive = RotorDrive::kOpenLoop;
      out.rotor_command = descent_rotor_command(config_, elapsed_s);
      break;
  }
  if (out.drive == RotorDrive::kClosedLoop) {
    last_reference_ = out.reference;
    out.start_flight = start_flight_pending_;
  }
  start_flight_pending_ = false;
  return out;
}

template <typename T>
CommandResult FlightModeMachine<T>::decide(const FlightModeInputs<T>& in) {
  CommandResult result = CommandResult::kNoCommand;
  if (in.now_us < mode_since_us_) ++counters_.time_reversals;
  if (in.command.kind == CommandKind::kKill) {
    ++counters_.kills;
    if (mode_ != FlightMode::kDisarmed) enter(FlightMode::kDisarmed, in.now_us);
    result = CommandResult::kAccepted;
  } else {
    const Facts f = facts(in);
    apply_conditions(in, f);
    result = apply_command(in);
  }
  if (in.command.kind != CommandKind::kNone) {
    ++counters_.command_results[static_cast<std::size_t>(result)];
    if (in.command.kind == CommandKind::kArm && result != CommandResult::kAccepted) {
      ++counters_.arm_refusals[static_cast<std::size_t>(result)];
    }
  }
  return result;
}

template <typename T>
FlightModeOutput<T> FlightModeMachine<T>::output_after(const FlightModeInputs<T>& in, CommandResult decided) {
  FlightModeOutput<T> out = output(in);
  out.command_result = decided;
  out.acknowledge_boot_faults =
      in.command.kind == CommandKind::kAcknowledgeBootFaults && decided == CommandResult::kAccepted;
  last_update_us_ = in.now_us;
  return out;
}

}  // namespace fc::app
