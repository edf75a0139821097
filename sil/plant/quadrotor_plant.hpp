// The simulated quadrotor: the paper's 6-DOF rigid-body model ("Modeling and Problem
// Formulation"), integrated with classic fourth-order Runge-Kutta.
//
// Frames and units (as in firmware/interfaces/vehicle_io.hpp and the paper):
//  - inertial frame: x, y, z in m, z pointing DOWN (gravity is +g along z; z = -2.5 m is
//    2.5 m above the origin); velocity in m/s; translational acceleration in m/s^2;
//  - attitude: roll-pitch-yaw Euler angles (phi, theta, psi) in rad, body-to-inertial
//    rotation R = Rz(psi) Ry(theta) Rx(phi); angles are integrated as they are, never wrapped;
//  - body rates (omega_x, omega_y, omega_z) in rad/s about the body axes;
//  - rotor speeds w1..w4 in rad/s, numbered as in the paper's Eq. 1; rotors are ideal
//    (speed = command), as in the paper, unless the parameters give them a first-order lag
//    and an acceleration limit (docs/plant-realism.md);
//  - time in s; forces in N; torques in N m, body axes.
//
// The plant shares no code with the controller: it sees only the plain structs of
// vehicle_io.hpp.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/interfaces/vehicle_io.hpp"
#include "sil/plant/disturbances.hpp"
#include "sil/plant/plant_params.hpp"

namespace sil {

class QuadrotorPlant {
 public:
  /// max_step_s: largest RK4 step advance() may take. Throws std::invalid_argument if the
  /// parameters are not physical (non-positive mass, inertia, C_L, rotor limit or step).
  /// The plant starts at the origin, at rest, at t = 0, with the rotors stopped.
  QuadrotorPlant(const PlantParams& params, const DisturbanceConfig& disturbances,
                 double max_step_s = 0.25e-3);

  /// Starts a new run: state and time as given, rotors stopped, counters zeroed
  /// (the plant is then as freshly constructed, apart from the state and time).
  void reset(const fc::VehicleState<double>& initial, double time_s = 0.0);

  /// Zero-order hold: the speeds are applied from now until the next call. Each entry is
  /// clamped to [0, rotor_speed_max_rad_s] (a motor cannot exceed its speed, nor reverse);
  /// a NaN entry is treated as 0 (rotor stopped) and counted in rejected_command_count().
  void set_rotor_speeds(const fc::RotorCommand<double>& command);

  /// Sets the rotors' present speed and command at once (a vehicle that starts in flight
  /// with lagged rotors; ideal rotors take the next command anyway).
  void spin_rotors_at(const fc::RotorCommand<double>& speeds);

  /// An external force (N, inertial frame: wind) held from now until the next call, added
  /// to the paper's F_d. Non-finite entries are treated as 0.
  void set_external_force_N(const std::array<double, 3>& force_N);

  /// Adds delta_v to the vehicle's velocity at once (a collision or a gust front: the
  /// "kick" fault of docs/plant-realism.md).
  void apply_velocity_change(const std::array<double, 3>& delta_v_m_s);

  /// The ground: a level plane at z = ground_z_m (z down) the vehicle cannot pass, with an
  /// inelastic, full-friction contact (a vehicle standing on its legs): when the vehicle is
  /// at or below the plane and not rising, it is put on the plane at rest and level (roll,
  /// pitch, velocity and body rates 0; x, y and yaw kept). Lift above the weight moves it up
  /// off the plane on the next step. Returns true when the vehicle is on the ground.
  /// Called once per tick by a runner that models the ground (the paper's plant has none).
  bool rest_on_ground(double ground_z_m);

  /// Integrates over duration_s (>= 0) with classic RK4, in equal steps no larger than
  /// max_step_s. Throws std::invalid_argument for a negative or non-finite duration.
  void advance(double duration_s);

  fc::VehicleState<double> state() const;
  double time_s() const;

  /// The rotor speeds commanded (after clamping and NaN rejection), rad/s.
  fc::RotorCommand<double> applied_rotor_speeds() const;
  /// The rotors' actual speeds now, rad/s: the command itself for ideal rotors, the lagged
  /// speeds otherwise.
  fc::RotorCommand<double> rotor_speeds() const;
  /// The lift coefficient in effect now (decays with lift_decay_per_s), N s^2.
  double lift_coeff_N_s2() const;
  /// Number of NaN rotor-speed entries received since construction / reset.
  std::size_t rejected_command_count() const;
  /// Number of non-NaN entries outside [0, rotor_speed_max_rad_s] (including +-inf) that
  /// were clamped, since construction / reset.
  std::size_t clamped_command_count() const;

  /// Truth for logging, at the current time: F_d in N (inertial frame).
  std::array<double, 3> disturbance_force_N() const;
  /// Truth for logging: the disturbance as the equivalent body torque (N m), whatever the
  /// configured reading (for kAngularAcceleration this is I times the printed term).
  std::array<double, 3> disturbance_torque_N_m() const;
  /// Truth for logging: the disturbance's contribution to omega_dot (rad/s^2, body axes).
  std::array<double, 3> disturbance_angular_acceleration_rad_s2() const;
  /// Current translational acceleration (x_ddot, y_ddot, z_ddot) in m/s^2, inertial frame,
  /// from the current state, time and held rotor command. It is the kinematic acceleration
  /// (gravity included: +g on z in free fall at rest), not an accelerometer's specific force.
  std::array<double, 3> acceleration_m_s2() const;

  const PlantParams& params() const;
  const DisturbanceConfig& disturbance_config() const;
  double max_step_s() const;

  /// The paper's initial conditions: x = -3, y = -1, z = -2.5 m, everything else 0.
  static fc::VehicleState<double> paper_initial_state();

  /// Length of the packed state vector: position, velocity, Euler angles, body rates.
  static constexpr std::size_t kStateSize = 12;

 private:
  bool has_rotor_dynamics() const;
  double lift_coeff_at(double time_s) const;
  void advance_rotors(double h_s);

  PlantParams params_;
  DisturbanceConfig disturbances_;
  double max_step_s_;

  std::array<double, kStateSize> x_{};  // packed as documented at kStateSize
  double time_s_ = 0.0;
  fc::RotorCommand<double> applied_{};
  fc::RotorCommand<double> rotor_speed_{};  // actual speeds (== applied_ for ideal rotors)
  std::array<double, 3> external_force_N_{};
  std::size_t rejected_count_ = 0;
  std::size_t clamped_count_ = 0;
};

}  // namespace sil
