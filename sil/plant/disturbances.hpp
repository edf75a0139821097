// The paper's periodic external disturbances ("Simulation Setup"), as true signals of time.
//
//   F_d   = (-1.6, 1.6, -0.8) sin(0.3 pi t)            N, inertial frame (z down)
//   tau_d = (-Ix, -Iy, -2 Iz) sin(0.2 pi t)             body axes
//
// t is simulation time in s. The inertias are the PLANT's (perturbed) ones.
//
// The paper adds tau_d AFTER the 1/I bracket of the attitude dynamics, which makes it an
// angular acceleration (rad/s^2) of magnitude ~Ix, i.e. ~0.006 rad/s^2: a thousand times
// weaker than the "-I sin" form suggests. The project's default (ERRATA) reads tau_d as a
// torque in N m entering inside the bracket,
//   omega_dot = I^-1 (tau + tau_d - Omega x (I Omega)),
// so that it causes -sin(0.2 pi t) rad/s^2 about x. Both readings are selectable.
//
// These functions are used both by the plant and to log the truth next to the estimates.
#pragma once

#include <array>
#include <numbers>

namespace sil {

enum class TorqueDisturbanceReading {
  kTorque,               ///< default: tau_d in N m, inside the 1/I bracket
  kAngularAcceleration,  ///< as printed: tau_d in rad/s^2, added after the bracket
};

struct DisturbanceConfig {
  bool enabled = true;  ///< false: all disturbances are identically zero
  TorqueDisturbanceReading torque_reading = TorqueDisturbanceReading::kTorque;
  double force_scale = 1.0;   ///< multiplies F_d (dimensionless)
  double torque_scale = 1.0;  ///< multiplies tau_d (dimensionless)
  /// Multiply the disturbances' angular frequencies (0.3 pi and 0.2 pi rad/s): 1 is the
  /// paper and the HDO's design point; other values judge the observer off its design.
  double force_frequency_scale = 1.0;
  double torque_frequency_scale = 1.0;
};

/// Amplitudes and angular frequencies of the paper's disturbance signals.
inline constexpr std::array<double, 3> kForceDisturbanceAmplitude_N{-1.6, 1.6, -0.8};
inline constexpr double kForceDisturbanceFrequency_rad_s = 0.3 * std::numbers::pi;
/// tau_d amplitude per unit inertia: tau_d_i = kTorqueDisturbancePerInertia[i] I_i sin(...).
inline constexpr std::array<double, 3> kTorqueDisturbancePerInertia{-1.0, -1.0, -2.0};
inline constexpr double kTorqueDisturbanceFrequency_rad_s = 0.2 * std::numbers::pi;

/// F_d(t) in N, inertial frame, scaled by force_scale; zero when disabled.
std::array<double, 3> disturbance_force_N(const DisturbanceConfig& config, double time_s);

/// tau_d(t) exactly as printed, (-Ix, -Iy, -2 Iz) sin(0.2 pi t) times torque_scale; zero
/// when disabled. Its unit depends on the reading: N m for kTorque, rad/s^2 for
/// kAngularAcceleration.
std::array<double, 3> disturbance_torque_term(const DisturbanceConfig& config,
                                              const std::array<double, 3>& inertia_kg_m2,
                                              double time_s);

/// The torque (N m, body axes) equivalent to the disturbance under the configured reading:
/// the printed term for kTorque, I times it for kAngularAcceleration.
std::array<double, 3> disturbance_torque_N_m(const DisturbanceConfig& config,
                                             const std::array<double, 3>& inertia_kg_m2,
                                             double time_s);

/// The angular acceleration (rad/s^2, body axes) the disturbance adds to omega_dot under
/// the configured reading: the printed term divided by I for kTorque (so -sin(0.2 pi t) on
/// x), the printed term itself for kAngularAcceleration.
std::array<double, 3> disturbance_angular_acceleration_rad_s2(
    const DisturbanceConfig& config, const std::array<double, 3>& inertia_kg_m2,
    double time_s);

}  // namespace sil
