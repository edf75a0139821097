// The failsafe for a stale or invalid state: what a vehicle that receives its whole state over
// CAN can do without it. No attitude, no position, so no feedback at all: every rotor at the
// same speed (zero roll, pitch and yaw torque demand: the "level" command, Eq. (1) with equal
// speeds), the total lift a little below the weight so the vehicle sinks, then the rotors stop.
//
//   f(t) = f0 + (f1 - f0) min(t / T_r, 1)   for 0 <= t < T_stop,   f = 0 from T_stop on
//   lift(t) = f(t) m g,   omega(t) = sqrt(lift(t) / (4 C_L))  (each rotor carries a quarter)
//
// f0 = descent_lift_start_over_weight, f1 = descent_lift_end_over_weight, T_r = descent_ramp_s,
// T_stop = descent_stop_after_s (flight_mode_config.hpp). Bound (docs/flight-modes.md §3): with
// the nominal lift coefficient and no drag, the descent speed at t >= T_r is at most
//   v(t) = g [ (1 - (f0 + f1) / 2) T_r + (1 - f1)(t - T_r) ],
// drag only lowers it; the commanded lift never leaves [f1, f0] m g before T_stop. Rotors that
// give a fraction e less lift than nominal scale f0 and f1 by (1 - e). What it cannot bound:
// a lift-coefficient error larger than 1 - f0 may make the vehicle climb or hover instead, and a
// vehicle higher than the distance the profile covers by T_stop falls with the rotors stopped.
// Cost: one division and one sqrt; no state.
#pragma once

#include "firmware/app/flight_mode_config.hpp"
#include "firmware/interfaces/vehicle_io.hpp"

namespace fc::app {

/// Lift over weight of the descent at `elapsed_s` after its start (0 from T_stop on; f0 for a
/// non-finite or negative time: the start of the profile).
template <typename T>
T descent_lift_over_weight(const FlightModeConfig<T>& c, T elapsed_s) {
  if (!(elapsed_s > T(0))) return c.descent_lift_start_over_weight;
  if (elapsed_s >= c.descent_stop_after_s) return T(0);
  const T progress = math::clamp(elapsed_s / c.descent_ramp_s, T(0), T(1));
  return c.descent_lift_start_over_weight +
         (c.descent_lift_end_over_weight - c.descent_lift_start_over_weight) * progress;
}

/// The same speed on every rotor for the descent's lift at `elapsed_s` (clamped to the motor
/// ceiling; 0 from T_stop on).
template <typename T>
RotorCommand<T> descent_rotor_command(const FlightModeConfig<T>& c, T elapsed_s) {
  const T lift_N = descent_lift_over_weight(c, elapsed_s) * c.weight_N();
  const T per_rotor_N = lift_N / T(kRotorCount);
  const T speed_rad_s = math::clamp(math::sqrt(per_rotor_N / c.vehicle.lift_coeff_N_s2), T(0),
                                    c.vehicle.rotor_speed_max_rad_s);
  RotorCommand<T> command;
  command.rotor_speed_rad_s.fill(speed_rad_s);
  return command;
}

/// The documented bound on the descent speed [m/s, down] at `elapsed_s` (no drag, vertical
/// thrust): the integral of g (1 - (1 - e) f) from 0, where the rotors give (1 - e) of the lift
/// the nominal coefficient predicts (e = lift_shortfall, 0 for the nominal vehicle; the paper's
/// perturbed plant has e = 0.05).
template <typename T>
T descent_speed_bound_m_s(const FlightModeConfig<T>& c, T elapsed_s, T lift_shortfall = T(0)) {
  const T g = c.vehicle.gravity_m_s2;
  const T k = T(1) - lift_shortfall;
  const T f0 = k * c.descent_lift_start_over_weight;
  const T f1 = k * c.descent_lift_end_over_weight;
  const T t = math::clamp(elapsed_s, T(0), c.descent_stop_after_s);
  if (t < c.descent_ramp_s) {
    return g * ((T(1) - f0) * t + (f0 - f1) * t * t / (T(2) * c.descent_ramp_s));
  }
  return g * ((T(1) - T(0.5) * (f0 + f1)) * c.descent_ramp_s + (T(1) - f1) * (t - c.descent_ramp_s));
}

}  // namespace fc::app
