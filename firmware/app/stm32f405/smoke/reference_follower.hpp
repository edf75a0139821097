// The smoke and timing images' stand-in for a vehicle: it follows the flight mode's
// reference exactly while the rotors run closed loop, stands still otherwise, and the ground
// (z = 0, z down) holds it up. It exercises the application's modes and links, not the control
// laws' limits (the emulated helix flight and its randomised sweep do that).
#pragma once

#include <cstddef>

#include "firmware/app/flight_mode_machine.hpp"
#include "firmware/interfaces/vehicle_io.hpp"

namespace fc::app {

inline void follow_reference(const FlightModeOutput<float>& mode, VehicleState<double>& vehicle) {
  if (mode.drive != RotorDrive::kClosedLoop) {
    for (double& v : vehicle.velocity_m_s) v = 0.0;  // held (or on the ground): at rest
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    // The vehicle's side works in double, as the plant's (it encodes with the plant's encoder).
    vehicle.position_m[i] = static_cast<double>(mode.reference.position_m[static_cast<int>(i)]);
    vehicle.velocity_m_s[i] = static_cast<double>(mode.reference.velocity_m_s[static_cast<int>(i)]);
  }
  vehicle.euler_rad[2] = static_cast<double>(mode.reference.yaw_rad);
  if (vehicle.position_m[2] > 0.0) {  // the ground holds it up (z down)
    vehicle.position_m[2] = 0.0;
    vehicle.velocity_m_s[2] = 0.0;
  }
}

}  // namespace fc::app
