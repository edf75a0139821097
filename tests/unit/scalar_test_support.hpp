// Helpers for tests typed over the scalars the core is instantiated for (float, double,
// fc::Q32): runtime conversions (host only, fixed_point_host.hpp) and a value no
// finiteness guard lets through (NaN in floating point; the saturated +max, which
// is_finite() reports as not finite, in Q32).
#pragma once

#include <limits>
#include <type_traits>

#include "firmware/math/fixed_point.hpp"
#include "firmware/math/fixed_point_host.hpp"

namespace fc::scalar_test {

template <typename T>
double as_double(T x) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(x);
  } else {
    return math::to_double(x);
  }
}

template <typename T>
T from_double(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    return math::from_double_host<std::int64_t, 32>(v);
  }
}

template <typename T>
T not_finite() {
  if constexpr (std::is_floating_point_v<T>) {
    return std::numeric_limits<T>::quiet_NaN();
  } else {
    return T::max_value();
  }
}

/// +inf in floating point; the saturated +max (Q32's "infinity", not finite) in Q32.
template <typename T>
T infinite() {
  if constexpr (std::is_floating_point_v<T>) {
    return std::numeric_limits<T>::infinity();
  } else {
    return T::max_value();
  }
}

/// A value below zero that no ordering test lets through as non-negative: NaN in floating
/// point (every comparison false), the saturated -max in Q32.
template <typename T>
T not_non_negative() {
  if constexpr (std::is_floating_point_v<T>) {
    return std::numeric_limits<T>::quiet_NaN();
  } else {
    return T::min_value();
  }
}

/// The resolution a test compares at: float's and Q32's few ulps of O(1) values.
template <typename T>
double tolerance() {
  if constexpr (std::is_same_v<T, double>) {
    return 1e-12;
  } else {
    return 1e-5;
  }
}

}  // namespace fc::scalar_test
