// fc::Fixed<Storage, FractionBits>: a saturating binary fixed-point scalar (docs/fixed-point.md).
//
// A value is raw * 2^-FractionBits with raw a signed Storage integer. The controller's
// format is Q31.32 in int64 (fc::Q32, below): range +-2^31 (2.1e9) at a resolution of
// 2^-32 (2.3e-10), enough for position errors of 1e-4 m (4e5 steps) and for the mixer's
// intermediates (rotor speed squared 2.5e5, lift over the yaw coefficient 5e6) in one
// format. An int32 Q15.16 cannot hold both ends (2^15 = 32768 < 2.5e5 and 1.5e-5 steps).
//
// Rules (all tested in tests/unit/fixed_point_arithmetic_test.cpp):
// - Range is symmetric, [-max, +max] with max = the storage's largest value; the raw
//   value INT_MIN never exists, so negation and abs are total.
// - +max and -max are the "infinities": any result beyond the range saturates onto them
//   and increments the sticky overflow counter (fixed_overflow_count()). is_finite() is
//   false exactly on them, so the core's NaN/inf guards also catch saturated values.
// - * and / round to nearest, ties away from zero (computed on magnitudes, then signed:
//   the rounding is symmetric, round(-x) = -round(x)). + and - are exact or saturate.
// - x / 0 saturates to +-max (0 / 0 gives 0) and counts; nothing is undefined behaviour:
//   all bit manipulation happens on unsigned magnitudes.
// - Construction: from integers (saturating, counted) and from compile-time constants
//   only: the double constructor is consteval, so T(0.25) compiles and T(runtime_double)
//   does not. Runtime conversions to and from double exist for host logging and tests in
//   fixed_point_host.hpp, which no target code includes.
// Overflow inside a constant expression is a compile error (the counter is not constexpr).
#pragma once

#include <atomic>
#include <compare>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "firmware/math/wide_integer.hpp"

namespace fc::math {

namespace fixed_detail {
// Sticky: only reset by reset_fixed_overflow_count(). Relaxed atomic: one LDREX/STREX
// loop on the Cortex-M3, and only on the (rare) overflow path. On a Linux host one counter
// per thread: the campaign flies flights on parallel threads, each resetting and reading
// the counter of its own flight (one shared counter mixed the flights' counts).
#if defined(__linux__)
inline thread_local std::atomic<std::uint32_t> g_overflow_count{0};
#else
inline std::atomic<std::uint32_t> g_overflow_count{0};
#endif
inline void note_overflow() { g_overflow_count.fetch_add(1U, std::memory_order_relaxed); }
}  // namespace fixed_detail

/// Number of saturations (overflow, division by zero, domain errors of the math
/// functions) since start or the last reset, over every Fixed format.
inline std::uint32_t fixed_overflow_count() {
  return fixed_detail::g_overflow_count.load(std::memory_order_relaxed);
}
inline void reset_fixed_overflow_count() {
  fixed_detail::g_overflow_count.store(0U, std::memory_order_relaxed);
}

template <typename Storage, int FractionBits>
class Fixed {
  static_assert(std::is_same_v<Storage, std::int32_t> || std::is_same_v<Storage, std::int64_t>,
                "Fixed supports int32 and int64 storage");
  static_assert(FractionBits > 0 && FractionBits < std::numeric_limits<Storage>::digits,
                "at least one fraction bit and one integer bit");

 public:
  using storage_type = Storage;
  static constexpr int kFractionBits = FractionBits;
  static constexpr Storage kMaxRaw = std::numeric_limits<Storage>::max();
  static constexpr std::uint64_t kMaxMagnitude = static_cast<std::uint64_t>(kMaxRaw);
  static constexpr std::uint64_t kOneRaw = std::uint64_t{1} << FractionBits;

  constexpr Fixed() = default;

  /// From an integer, saturating (and counting) beyond the range.
  template <std::integral I>
    requires(!std::is_same_v<I, bool>)
  constexpr explicit Fixed(I value) : raw_(from_integer(value)) {}

  /// From a compile-time constant, rounded to nearest (ties away from zero). consteval:
  /// a runtime double cannot reach the target path. Out of range or NaN fails to compile.
  consteval explicit Fixed(double value) : raw_(from_constant(value)) {}

  /// round(num / den) for integer num, den (the exact form of a rational constant).
  static consteval Fixed from_ratio(std::int64_t num, std::int64_t den) {
    return from_magnitude(divide_magnitudes(magnitude(num), magnitude(den)), (num < 0) != (den < 0));
  }

  /// The raw value, saturated into [-max, max] (INT_MIN counts as an overflow).
  static constexpr Fixed from_raw(Storage raw) {
    Fixed f;
    if (raw < -kMaxRaw) {
      fixed_detail::note_overflow();
      f.raw_ = -kMaxRaw;
    } else {
      f.raw_ = raw;
    }
    return f;
  }

  /// A signed magnitude (sign applied after rounding), saturating beyond max.
  static constexpr Fixed from_magnitude(std::uint64_t mag, bool negative) {
    Fixed f;
    if (mag > kMaxMagnitude) {
      fixed_detail::note_overflow();
      mag = kMaxMagnitude;
    }
    const Storage s = static_cast<Storage>(mag);
    f.raw_ = negative ? static_cast<Storage>(-s) : s;
    return f;
  }

  static constexpr Fixed max_value() { return from_raw(kMaxRaw); }
  static constexpr Fixed min_value() { return from_raw(-kMaxRaw); }
  /// One unit in the last place, 2^-FractionBits.
  static constexpr Fixed lsb() { return from_raw(1); }

  constexpr Storage raw() const { return raw_; }
  constexpr bool is_saturated() const { return raw_ == kMaxRaw || raw_ == -kMaxRaw; }
  constexpr bool is_negative() const { return raw_ < 0; }
  constexpr std::uint64_t magnitude() const { return magnitude(raw_); }

  // --- Arithmetic -------------------------------------------------------------------
  constexpr Fixed operator-() const { return from_raw(static_cast<Storage>(-raw_)); }
  constexpr Fixed operator+() const { return *this; }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return saturate_sum(a.raw_, b.raw_, false); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return saturate_sum(a.raw_, b.raw_, true); }

  /// round(a b 2^-F), ties away from zero, saturating.
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    const std::uint64_t am = a.magnitude();
    const std::uint64_t bm = b.magnitude();
    const bool negative = a.is_negative() != b.is_negative();
    // Both magnitudes below 2^32 raw (below 1.0 in Q31.32: errors, angles, most
    // coefficients): the product is one 32 x 32 -> 64 multiply (one UMULL), not four, and
    // the same value as the general path.
    if (((am | bm) >> 32) == 0U) {
      const std::uint64_t p = am * bm;
      return from_magnitude((p >> FractionBits) + ((p >> (FractionBits - 1)) & 1U), negative);
    }
    const wide::U128 p = wide::mul_u64(am, bm);
    return from_wide(wide::round_shift_right(p, FractionBits), negative);
  }

  /// round(a 2^F / b), ties away from zero, saturating; x / 0 = +-max (0 / 0 = 0), counted.
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    const bool negative = a.is_negative() != b.is_negative();
    if (b.raw_ == 0) {
      fixed_detail::note_overflow();
      if (a.raw_ == 0) return Fixed{};
      return from_raw(a.is_negative() ? -kMaxRaw : kMaxRaw);
    }
    return from_magnitude(divide_magnitudes(a.magnitude(), b.magnitude()), negative);
  }

  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) = default;
  friend constexpr auto operator<=>(Fixed a, Fixed b) = default;

 private:
  Storage raw_ = 0;

  static constexpr std::uint64_t magnitude(std::int64_t v) {
    // Unsigned negation: defined for every v, INT64_MIN included.
    return v < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  }

  template <std::integral I>
  static constexpr Storage from_integer(I value) {
    const bool negative = value < 0;
    // Magnitude of any integer type, computed without negating a signed value.
    const std::uint64_t mag = negative ? std::uint64_t{0} - static_cast<std::uint64_t>(value)
                                       : static_cast<std::uint64_t>(value);
    if (mag > (kMaxMagnitude >> FractionBits)) return from_magnitude(kMaxMagnitude + 1U, negative).raw_;
    return from_magnitude(mag << FractionBits, negative).raw_;
  }

  static consteval Storage from_constant(double value) {
    if (!(value == value)) not_a_constant();
    const bool negative = value < 0.0;
    double scaled = negative ? -value : value;
    for (int i = 0; i < FractionBits; ++i) scaled *= 2.0;  // exact: a power of two
    if (!(scaled < static_cast<double>(kMaxMagnitude))) not_a_constant();
    const double rounded = scaled + 0.5;  // ties away from zero; floor by the cast
    const std::uint64_t mag = static_cast<std::uint64_t>(rounded);
    const Storage s = static_cast<Storage>(mag);
    return negative ? static_cast<Storage>(-s) : s;
  }
  // Not constexpr: reaching it inside a constant evaluation is a compile error.
  static void not_a_constant() {}

  static constexpr Fixed from_wide(wide::U128 mag, bool negative) {
    if (mag.hi != 0U) return from_magnitude(kMaxMagnitude + 1U, negative);
    return from_magnitude(mag.lo, negative);
  }

  /// round(a 2^F / b) for magnitudes, b > 0; above max it returns max + 1 (saturates).
  static constexpr std::uint64_t divide_magnitudes(std::uint64_t a, std::uint64_t b) {
    if (b == 0U) {
      fixed_detail::note_overflow();
      return a == 0U ? 0U : kMaxMagnitude;
    }
    const wide::U128 n = wide::shift_left(wide::U128{0, a}, FractionBits);
    if (n.hi >= b) return kMaxMagnitude + 1U;  // quotient >= 2^64
    const wide::DivResult d = wide::divide_u128(n, b);
    // Round half away from zero: up when 2 r >= b, written without overflowing 2 r.
    if (d.remainder >= b - d.remainder) {
      if (d.quotient == std::numeric_limits<std::uint64_t>::max()) return kMaxMagnitude + 1U;
      return d.quotient + 1U;
    }
    return d.quotient;
  }

  static constexpr Fixed saturate_sum(Storage a, Storage b, bool subtract) {
    // Sum in 64 bits when it cannot overflow (int32 storage), else the checked builtin.
    if constexpr (std::is_same_v<Storage, std::int32_t>) {
      const std::int64_t s = subtract ? std::int64_t{a} - b : std::int64_t{a} + b;
      if (s > kMaxRaw || s < -std::int64_t{kMaxRaw}) {
        return from_magnitude(kMaxMagnitude + 1U, s < 0);
      }
      return from_raw(static_cast<Storage>(s));
    } else {
      Storage s = 0;
      const bool wrapped = subtract ? __builtin_sub_overflow(a, b, &s) : __builtin_add_overflow(a, b, &s);
      if (wrapped) {
        // The true result has the sign of a (a - b wraps only when a and -b share a sign).
        return from_magnitude(kMaxMagnitude + 1U, a < 0);
      }
      return from_raw(s);  // INT64_MIN (exactly -2^63) saturates and counts here
    }
  }
};

/// The controller's format: Q31.32 in int64 (docs/fixed-point.md, "Format").
using Q32 = Fixed<std::int64_t, 32>;

template <typename T>
inline constexpr bool kIsFixed = false;
template <typename S, int F>
inline constexpr bool kIsFixed<Fixed<S, F>> = true;

}  // namespace fc::math

namespace fc {
using math::Fixed;
using math::Q32;
}  // namespace fc
