// IEEE 754 binary16 ("float16" in DSDL) <-> float, for the standard messages that carry
// half-precision values (uavcan.equipment.ahrs.RawIMU). No heap, no double arithmetic.
//
// binary16: sign 1, exponent 5 (bias 15), fraction 10. Largest finite 65504; smallest
// normal 2^-14; relative step 2^-10 (about 1e-3), so a value in [2^e, 2^(e+1)) is carried
// to within 2^(e-11) (half a step). The encoder rounds to nearest, ties to even (what a
// hardware conversion does); beyond 65504 it gives +-inf, NaN stays NaN. The decoder is
// exact (every binary16 value is a float).
#pragma once

#include <bit>
#include <cstdint>

namespace fc::protocol {

constexpr std::uint16_t float16_bits_from_float(float value) {
  const std::uint32_t f = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = (f >> 16U) & 0x8000U;
  const std::uint32_t exponent = (f >> 23U) & 0xFFU;
  std::uint32_t mantissa = f & 0x7FFFFFU;
  if (exponent == 0xFFU) {  // inf or NaN (a NaN keeps a set quiet bit)
    return static_cast<std::uint16_t>(sign | 0x7C00U | (mantissa != 0U ? 0x200U : 0U));
  }
  const int e = static_cast<int>(exponent) - 127 + 15;
  if (e >= 31) return static_cast<std::uint16_t>(sign | 0x7C00U);  // overflow: inf
  if (e <= 0) {
    // Subnormal binary16 (or zero): shift the full significand into place, round to even.
    if (e < -10) return static_cast<std::uint16_t>(sign);
    mantissa |= 0x800000U;
    const auto shift = static_cast<std::uint32_t>(14 - e);  // 14..24
    const std::uint32_t half = 1U << (shift - 1U);
    const std::uint32_t rest = mantissa & ((1U << shift) - 1U);
    std::uint32_t out = mantissa >> shift;
    if (rest > half || (rest == half && (out & 1U) != 0U)) ++out;
    return static_cast<std::uint16_t>(sign | out);
  }
  const std::uint32_t rest = mantissa & 0x1FFFU;
  std::uint32_t out = (static_cast<std::uint32_t>(e) << 10U) | (mantissa >> 13U);
  if (rest > 0x1000U || (rest == 0x1000U && (out & 1U) != 0U)) ++out;  // may carry into inf: correct
  return static_cast<std::uint16_t>(sign | out);
}

constexpr float float_from_float16_bits(std::uint16_t h) {
  const std::uint32_t sign = (static_cast<std::uint32_t>(h) & 0x8000U) << 16U;
  const std::uint32_t exponent = (static_cast<std::uint32_t>(h) >> 10U) & 0x1FU;
  std::uint32_t mantissa = static_cast<std::uint32_t>(h) & 0x3FFU;
  if (exponent == 0x1FU) return std::bit_cast<float>(sign | 0x7F800000U | (mantissa << 13U));
  if (exponent == 0U) {
    if (mantissa == 0U) return std::bit_cast<float>(sign);
    // Subnormal: normalise into a float's normal range.
    std::uint32_t e = 127U - 15U + 1U;
    while ((mantissa & 0x400U) == 0U) {
      mantissa <<= 1U;
      --e;
    }
    mantissa &= 0x3FFU;
    return std::bit_cast<float>(sign | (e << 23U) | (mantissa << 13U));
  }
  return std::bit_cast<float>(sign | ((exponent + 127U - 15U) << 23U) | (mantissa << 13U));
}

}  // namespace fc::protocol
