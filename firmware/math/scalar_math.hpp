// The one door through which the control core reaches elementary functions.
//
// Every law and observer is a template over its scalar type. Routing sin, sqrt, atanh
// and the signed fractional powers of the HOSM observer through these overloads keeps
// a float build in single precision (no silent promotion to double: the float overloads
// of <cmath> are named explicitly) and gives the fixed-point type one place to plug in
// its own implementations.
#pragma once

#include <cmath>
#include <type_traits>

#include "firmware/math/fixed_point_math.hpp"  // the same functions for fc::Q32
#include "firmware/math/float_trigonometry.hpp"

namespace fc::math {

template <typename T>
concept FloatingScalar = std::is_same_v<T, float> || std::is_same_v<T, double>;

// --- Trigonometry ---------------------------------------------------------------
// The Cortex-M4F images take sin, cos and tan of a float from float_trigonometry.hpp
// (newlib's reduction costs 3 kB of flash there); the host keeps its libm, so every figure
// measured on the host stays as it was. The emulated flights compare the two
// (docs/target.md: the emulated helix against the host float build).
#if defined(FC_MATH_OWN_FLOAT_TRIG)
// Inlined so that each call site sees the `const` reduction (float_trigonometry.hpp) and the
// sin and cos of one angle share it.
[[gnu::always_inline]] inline float sin(float x) { return float_sin(x); }
[[gnu::always_inline]] inline float cos(float x) { return float_cos(x); }
[[gnu::always_inline]] inline float tan(float x) { return float_tan(x); }
#else
inline float sin(float x) { return std::sin(x); }
inline float cos(float x) { return std::cos(x); }
inline float tan(float x) { return std::tan(x); }
#endif
inline double sin(double x) { return std::sin(x); }
inline double cos(double x) { return std::cos(x); }
inline double tan(double x) { return std::tan(x); }
inline float asin(float x) { return std::asin(x); }
inline double asin(double x) { return std::asin(x); }
inline float atan(float x) { return std::atan(x); }
inline double atan(double x) { return std::atan(x); }
inline float atan2(float y, float x) { return std::atan2(y, x); }
inline double atan2(double y, double x) { return std::atan2(y, x); }

// --- Roots, exponentials ----------------------------------------------------------
inline float sqrt(float x) { return std::sqrt(x); }
inline double sqrt(double x) { return std::sqrt(x); }
inline float cbrt(float x) { return std::cbrt(x); }
inline double cbrt(double x) { return std::cbrt(x); }
inline float exp(float x) { return std::exp(x); }
inline double exp(double x) { return std::exp(x); }
inline float log(float x) { return std::log(x); }
inline double log(double x) { return std::log(x); }
inline float floor(float x) { return std::floor(x); }
inline double floor(double x) { return std::floor(x); }
/// x y + z with one rounding (one VFMA instruction on the Cortex-M4F's FPU).
inline float fma(float x, float y, float z) { return std::fma(x, y, z); }
inline double fma(double x, double y, double z) { return std::fma(x, y, z); }

// --- Piecewise helpers --------------------------------------------------------------
template <FloatingScalar T>
constexpr T abs(T x) {
  return x < T(0) ? -x : x;
}

/// sign(0) = 0, as in the sliding-mode literature (the set-valued sign at 0 contains 0).
template <FloatingScalar T>
constexpr T sign(T x) {
  return x > T(0) ? T(1) : (x < T(0) ? T(-1) : T(0));
}

template <FloatingScalar T>
constexpr T clamp(T x, T lo, T hi) {
  // NaN compares false both ways: it lands on lo, so a clamp's output is always in range.
  return x < lo ? lo : (x > hi ? hi : (x == x ? x : lo));
}

template <FloatingScalar T>
constexpr T square(T x) {
  return x * x;
}

/// True for every value that is neither NaN nor infinite.
template <FloatingScalar T>
inline bool is_finite(T x) {
  return std::isfinite(x);
}

/// |x|^(1/2) sign(x): the continuous injection term of the HOSM observer's middle row.
template <FloatingScalar T>
inline T signed_pow_half(T x) {
  return sign(x) * sqrt(abs(x));
}

/// |x|^(2/3) sign(x): the first row of the HOSM observer. One cube root, squared,
/// instead of pow(), which costs several times more and would pull in double code.
template <FloatingScalar T>
inline T signed_pow_two_thirds(T x) {
  const T c = cbrt(abs(x));
  return sign(x) * c * c;
}

/// x^3 k, evaluated as ((x x) x) k: the HOSM's sliding-set threshold dt^3 k3. Q32 has
/// its own overload (fixed_point_math.hpp) that multiplies k in first, because dt^3 =
/// 1e-9 alone is 4 LSB of Q31.32.
template <FloatingScalar T>
constexpr T cube_times(T x, T k) {
  const T x2 = x * x;
  const T x3 = x2 * x;
  return x3 * k;
}

/// atanh(x) = 0.5 ln((1 + x) / (1 - x)) for |x| < 1: the PPC transform of Eq. (24).
template <FloatingScalar T>
inline T atanh(T x) {
  return T(0.5) * log((T(1) + x) / (T(1) - x));
}

/// Wraps an angle to [-pi, pi) without a loop (bounded time for any finite input).
template <FloatingScalar T>
inline T wrap_pi(T angle_rad) {
  constexpr T kPi = T(3.14159265358979323846);
  constexpr T kTwoPi = T(2) * kPi;
  return angle_rad - kTwoPi * floor((angle_rad + kPi) / kTwoPi);
}

// Unconstrained: Q32's consteval constructor rounds the literal at compile time.
template <typename T>
inline constexpr T kPi = T(3.14159265358979323846);

}  // namespace fc::math
