// Runtime conversions between fc::Fixed and double: for host logging, reports and tests
// only. No target translation unit includes this header (the flight path builds every
// constant at compile time, fixed_point.hpp); the names say which way each one rounds.
#pragma once

#include <cmath>
#include <ostream>

#include "firmware/math/fixed_point.hpp"

namespace fc::math {

/// Exact for |raw| < 2^53, else rounded to the nearest double.
template <typename S, int F>
double to_double(Fixed<S, F> x) {
  return std::ldexp(static_cast<double>(x.raw()), -F);
}

/// Exact: a long double (64-bit significand on x86-64) holds every int64 raw value.
template <typename S, int F>
long double to_long_double(Fixed<S, F> x) {
  return std::ldexp(static_cast<long double>(x.raw()), -F);
}

/// Nearest fixed value (ties away from zero), saturating (and counting) beyond the
/// range; NaN maps to 0 and counts, as a non-representable input.
template <typename S, int F>
Fixed<S, F> from_double_host(double v) {
  using Q = Fixed<S, F>;
  if (std::isnan(v)) {
    fixed_detail::note_overflow();
    return Q{};
  }
  const long double scaled = std::ldexp(static_cast<long double>(v), F);
  const long double limit = static_cast<long double>(Q::kMaxRaw);
  if (scaled >= limit) return Q::from_magnitude(Q::kMaxMagnitude + 1U, false);
  if (scaled <= -limit) return Q::from_magnitude(Q::kMaxMagnitude + 1U, true);
  return Q::from_raw(static_cast<S>(std::llround(scaled)));
}

template <typename S, int F>
std::ostream& operator<<(std::ostream& os, Fixed<S, F> x) {
  return os << to_double(x) << " (raw " << x.raw() << ")";
}

}  // namespace fc::math
