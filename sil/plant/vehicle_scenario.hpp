// Everything that makes one simulated flight differ from the paper's: the vehicle's true
// parameters against the controller's model, its rotors, the wind, the sensing chain,
// faults and the initial state. The default-constructed scenario IS the paper's experiment
// (every effect off), so a runner that never touches it reproduces the paper bit for bit.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/interfaces/vehicle_io.hpp"
#include "sil/plant/disturbances.hpp"
#include "sil/plant/fault_schedule.hpp"
#include "sil/plant/inertial_sensor_models.hpp"
#include "sil/plant/plant_params.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/plant/wind_model.hpp"

namespace sil {

/// Scales applied to the paper's perturbed column (1 = the paper's plant).
struct ParameterScales {
  double mass = 1.0;
  std::array<double, 3> inertia{1.0, 1.0, 1.0};
  double lift_coeff = 1.0;
  double yaw_coeff = 1.0;
  double drag = 1.0;
};

struct VehicleScenario {
  ParameterScales scales{};
  double rotor_time_constant_s = 0.0;     ///< 0: the paper's ideal rotors
  double rotor_accel_limit_rad_s2 = 0.0;  ///< 0: unbounded
  double lift_decay_per_s = 0.0;          ///< battery sag of C_L, fraction per second
  DisturbanceConfig disturbances{};
  WindParams wind{};
  SensorProfile sensors{};
  /// The raw sensors an onboard estimator fuses (docs/estimation.md); read only by a run
  /// that flies on the estimate, so they leave the truth-fed runs untouched.
  ImuParams imu = ImuParams::icm42688p();
  PoseFixParams pose{};
  FaultSchedule faults{};
  /// Initial position relative to where the reference starts (m), and initial velocity.
  std::array<double, 3> initial_offset_m{};
  std::array<double, 3> initial_velocity_m_s{};
  std::uint64_t seed = 1;

  /// The plant's parameters: the paper's perturbed column times the scales, plus rotors.
  PlantParams plant_params() const;
};

/// Nominal values of the effects for a "realistic" vehicle (docs/plant-realism.md).
inline constexpr double kTypicalRotorTimeConstant_s = 0.02;
inline constexpr double kTypicalRotorAccelLimit_rad_s2 = 5000.0;

}  // namespace sil
