// Conversions between the simulation's double and the controller's scalar, on the host
// side of the boundary only. For float and double they are the static_casts the
// experiment always used (results unchanged); for the fixed-point scalar they are the
// host-only rounding conversions of fixed_point_host.hpp (the core itself never converts).
#pragma once

#include <cstddef>

#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/math/fixed_point.hpp"
#include "firmware/math/fixed_point_host.hpp"

namespace sil {

template <typename T>
T from_host_double(double v) {
  if constexpr (fc::math::kIsFixed<T>) {
    return fc::math::from_double_host<typename T::storage_type, T::kFractionBits>(v);
  } else {
    return static_cast<T>(v);
  }
}

template <typename T>
double to_host_double(T v) {
  if constexpr (fc::math::kIsFixed<T>) {
    return fc::math::to_double(v);
  } else {
    return static_cast<double>(v);
  }
}

template <typename T>
fc::VehicleState<T> cast_state_from_host(const fc::VehicleState<double>& s) {
  if constexpr (fc::math::kIsFixed<T>) {
    fc::VehicleState<T> out;
    for (std::size_t i = 0; i < 3; ++i) {
      out.position_m[i] = from_host_double<T>(s.position_m[i]);
      out.velocity_m_s[i] = from_host_double<T>(s.velocity_m_s[i]);
      out.euler_rad[i] = from_host_double<T>(s.euler_rad[i]);
      out.body_rate_rad_s[i] = from_host_double<T>(s.body_rate_rad_s[i]);
    }
    return out;
  } else {
    return fc::cast_state<T>(s);
  }
}

}  // namespace sil
