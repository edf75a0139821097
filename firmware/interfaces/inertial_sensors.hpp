// Plain data of the raw sensors the onboard estimator fuses (docs/estimation.md): one IMU
// sample (gyro and accelerometer, body axes) and one pose fix from motion capture. Shared by
// the plant's sensor models (sil/plant) and the firmware's estimator (firmware/estimation):
// no behaviour here, only the values and their units, in the frames of vehicle_io.hpp
// (inertial z down, body z down, roll-pitch-yaw R = Rz(psi) Ry(theta) Rx(phi)).
#pragma once

#include <array>
#include <cstdint>

namespace fc {

/// One IMU sample at the IMU's rate (1 kHz here).
template <typename Scalar>
struct ImuSample {
  /// Angular rate about the body axes, rad/s, as the gyro reports it (bias and errors included).
  std::array<Scalar, 3> gyro_rad_s{};
  /// Specific force in body axes, m/s^2: f = R^T (a - g_vec), g_vec = (0, 0, +g) in the
  /// z-down inertial frame, so a vehicle at rest reads (0, 0, -g).
  std::array<Scalar, 3> specific_force_m_s2{};
  /// False when the sensor reported nothing usable this tick (a failed read).
  bool valid = false;
};

/// One motion-capture pose fix. It describes the vehicle `latency` before the tick it is
/// delivered on; the estimator knows that latency as a configured constant (the way
/// motion-capture links are usually characterised), the fix carries no time of its own.
template <typename Scalar>
struct PoseFix {
  std::array<Scalar, 3> position_m{};  ///< inertial frame, z down
  /// Body-to-inertial attitude as a unit quaternion (w, x, y, z), Hamilton convention:
  /// v_inertial = q v_body q*.
  std::array<Scalar, 4> attitude_wxyz{1, 0, 0, 0};
  bool valid = false;  ///< false: no fix on this tick (between frames or a dropout)
};

}  // namespace fc
