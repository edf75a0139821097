// 64 x 64 -> 128-bit unsigned products, rounding shifts and a 128 / 64 division, written
// with 32-bit halves only.
//
// The Cortex-M3 has a 32 x 32 -> 64 multiply (UMULL, one instruction) but no 128-bit type
// and no 64-bit divide; GCC offers no __int128 on 32-bit ARM. Writing the wide arithmetic
// once, in portable unsigned C++, gives the host and the microcontroller the same
// instruction-level algorithm and therefore bit-identical results. Every operation here
// is on unsigned integers, so nothing can overflow in the C++ sense (unsigned arithmetic
// wraps by definition) and no shift is ever applied to a negative value.
//
// Cost on a Cortex-M3 (counted by hand from the generated code shape, to be measured in
// ./tools/target): mul_u64 is 4 UMULL plus about 8 adds; divide_u128 is a 64-iteration
// restoring division, about 10 instructions per iteration.
#pragma once

#include <cstdint>

namespace fc::math::wide {

struct U128 {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
};

inline constexpr std::uint64_t kLow32 = 0xFFFF'FFFFULL;

/// Full 128-bit product of two 64-bit unsigned integers (schoolbook on 32-bit halves).
constexpr U128 mul_u64(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a0 = a & kLow32;
  const std::uint64_t a1 = a >> 32;
  const std::uint64_t b0 = b & kLow32;
  const std::uint64_t b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0;
  const std::uint64_t p01 = a0 * b1;
  const std::uint64_t p10 = a1 * b0;
  const std::uint64_t p11 = a1 * b1;
  // The middle column: at most 3 (2^32 - 1) < 2^34, no overflow.
  const std::uint64_t mid = (p00 >> 32) + (p01 & kLow32) + (p10 & kLow32);
  U128 r;
  r.lo = (mid << 32) | (p00 & kLow32);
  r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  return r;
}

constexpr U128 add(U128 a, U128 b) {
  U128 r;
  r.lo = a.lo + b.lo;
  r.hi = a.hi + b.hi + (r.lo < a.lo ? 1U : 0U);
  return r;
}

constexpr U128 sub(U128 a, U128 b) {  // requires a >= b
  U128 r;
  r.lo = a.lo - b.lo;
  r.hi = a.hi - b.hi - (a.lo < b.lo ? 1U : 0U);
  return r;
}

constexpr bool less(U128 a, U128 b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

/// a << s for 0 <= s < 128 (bits shifted out of the top are lost).
constexpr U128 shift_left(U128 a, int s) {
  if (s == 0) return a;
  if (s >= 64) return U128{a.lo << (s - 64), 0};
  return U128{(a.hi << s) | (a.lo >> (64 - s)), a.lo << s};
}

/// a >> s for 0 <= s < 128 (truncating).
constexpr U128 shift_right(U128 a, int s) {
  if (s == 0) return a;
  if (s >= 64) return U128{0, a.hi >> (s - 64)};
  return U128{a.hi >> s, (a.lo >> s) | (a.hi << (64 - s))};
}

/// round(a / 2^s), ties away from zero (a is a magnitude), 0 < s < 128. The addition of
/// 2^(s-1) cannot wrap for any a below 2^127, which every caller guarantees.
constexpr U128 round_shift_right(U128 a, int s) {
  if (s == 0) return a;
  return shift_right(add(a, shift_left(U128{0, 1}, s - 1)), s);
}

struct DivResult {
  std::uint64_t quotient = 0;
  std::uint64_t remainder = 0;
};

/// floor(n / d) and its remainder for a 128-bit n whose quotient fits 64 bits
/// (the caller checks n.hi < d, which guarantees it) and d > 0. Restoring division,
/// one quotient bit per iteration, always 64 iterations (constant time).
constexpr DivResult divide_u128(U128 n, std::uint64_t d) {
  std::uint64_t rem = n.hi;
  std::uint64_t q = 0;
  for (int i = 63; i >= 0; --i) {
    const bool carry = (rem >> 63) != 0U;
    rem = (rem << 1) | ((n.lo >> i) & 1U);
    q <<= 1;
    // With the carry the true remainder is >= 2^64 > d; the wrapping subtraction then
    // yields the exact (< d) result.
    if (carry || rem >= d) {
      rem -= d;
      q |= 1U;
    }
  }
  return DivResult{q, rem};
}

/// Index of the highest set bit (0..63); x must be nonzero. A loop-free binary search,
/// so the count is the same for every input (the CLZ instruction would do on the target;
/// this form keeps the code portable and constexpr).
constexpr int highest_bit(std::uint64_t x) {
  int n = 0;
  if (x >= (1ULL << 32)) { n += 32; x >>= 32; }
  if (x >= (1ULL << 16)) { n += 16; x >>= 16; }
  if (x >= (1ULL << 8)) { n += 8; x >>= 8; }
  if (x >= (1ULL << 4)) { n += 4; x >>= 4; }
  if (x >= (1ULL << 2)) { n += 2; x >>= 2; }
  if (x >= (1ULL << 1)) { n += 1; }
  return n;
}

struct SqrtResult {
  std::uint64_t root = 0;
  std::uint64_t remainder = 0;
};

/// floor(sqrt(n)) and n - root^2 for a 128-bit n whose root is below 2^61, digit by
/// digit (two input bits per step, `pairs` steps from bit 2 pairs - 1 down). Exact.
constexpr SqrtResult isqrt_u128(U128 n, int pairs) {
  std::uint64_t root = 0;
  std::uint64_t rem = 0;
  for (int i = pairs - 1; i >= 0; --i) {
    const std::uint64_t two_bits = shift_right(n, 2 * i).lo & 3U;
    rem = (rem << 2) | two_bits;  // rem <= 2 root < 2^61 before the shift: no loss
    const std::uint64_t trial = (root << 2) | 1U;
    root <<= 1;
    if (rem >= trial) {
      rem -= trial;
      root |= 1U;
    }
  }
  return SqrtResult{root, rem};
}

}  // namespace fc::math::wide
