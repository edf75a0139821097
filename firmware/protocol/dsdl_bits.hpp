// Scalars in the UAVCAN v0 / DroneCAN DSDL bit order, so our payloads are exactly what a
// DSDL compiler (libcanard's canardEncodeScalar) produces for the same definition.
//
// The rule: fields follow each other in one bit stream, and stream bit i is bit (7 - i%8)
// of byte i/8 (most significant bit first). A value of L bits enters the stream as its
// little-endian bytes, each most significant bit first; the last, partial byte carries
// only its L%8 low bits. Example: uint12 0xABC at offset 0 -> bytes 0xBC, 0xA0.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fc::protocol {

/// Writes the low bit_length (1..32) bits of value at bit_offset. Returns false, writing
/// nothing, when they do not fit in the buffer or bit_length is out of range.
namespace detail {
/// Up to 8 bits at an arbitrary bit offset, MSB first in the stream (DSDL v0 packs each
/// 8-bit chunk of a value most significant bit first): a 16-bit window over the two bytes
/// the chunk can touch, instead of a loop over single bits.
constexpr std::uint32_t read_chunk(const std::uint8_t* buffer, std::size_t buffer_bytes, std::size_t bit_offset,
                                   unsigned bits) {
  const std::size_t index = bit_offset / 8U;
  const unsigned shift = static_cast<unsigned>(bit_offset % 8U);
  const unsigned window = (static_cast<unsigned>(buffer[index]) << 8U) |
                          (index + 1U < buffer_bytes ? static_cast<unsigned>(buffer[index + 1U]) : 0U);
  return (window >> (16U - shift - bits)) & ((1U << bits) - 1U);
}

constexpr void write_chunk(std::uint8_t* buffer, std::size_t buffer_bytes, std::size_t bit_offset, unsigned chunk,
                           unsigned bits) {
  const std::size_t index = bit_offset / 8U;
  const unsigned shift = 16U - static_cast<unsigned>(bit_offset % 8U) - bits;
  const unsigned mask = ((1U << bits) - 1U) << shift;
  const unsigned placed = (chunk << shift) & mask;
  buffer[index] = static_cast<std::uint8_t>((buffer[index] & ~(mask >> 8U)) | (placed >> 8U));
  if (index + 1U < buffer_bytes) {
    buffer[index + 1U] = static_cast<std::uint8_t>((buffer[index + 1U] & ~(mask & 0xFFU)) | (placed & 0xFFU));
  }
}
}  // namespace detail

constexpr bool dsdl_write_unsigned(std::uint8_t* buffer, std::size_t buffer_bytes, std::size_t bit_offset,
                                   std::uint32_t value, unsigned bit_length) {
  if (bit_length < 1U || bit_length > 32U || bit_offset + bit_length > buffer_bytes * 8U) return false;
  std::size_t out = bit_offset;
  for (unsigned chunk_start = 0; chunk_start < bit_length; chunk_start += 8U) {
    const unsigned chunk_bits = bit_length - chunk_start < 8U ? bit_length - chunk_start : 8U;
    const unsigned chunk = static_cast<unsigned>((value >> chunk_start) & ((1U << chunk_bits) - 1U));
    detail::write_chunk(buffer, buffer_bytes, out, chunk, chunk_bits);
    out += chunk_bits;
  }
  return true;
}

constexpr bool dsdl_write_signed(std::uint8_t* buffer, std::size_t buffer_bytes, std::size_t bit_offset,
                                 std::int32_t value, unsigned bit_length) {
  return dsdl_write_unsigned(buffer, buffer_bytes, bit_offset, static_cast<std::uint32_t>(value), bit_length);
}

/// Reads bit_length (1..32) bits at bit_offset; 0 when they lie outside the buffer.
constexpr std::uint32_t dsdl_read_unsigned(const std::uint8_t* buffer, std::size_t buffer_bytes,
                                           std::size_t bit_offset, unsigned bit_length) {
  if (bit_length < 1U || bit_length > 32U || bit_offset + bit_length > buffer_bytes * 8U) return 0U;
  std::uint32_t value = 0;
  std::size_t in = bit_offset;
  // At most 4 chunks: unrolled, a read at a constant offset and length folds to a few shifts.
#pragma GCC unroll 4
  for (unsigned chunk_start = 0; chunk_start < bit_length; chunk_start += 8U) {
    const unsigned chunk_bits = bit_length - chunk_start < 8U ? bit_length - chunk_start : 8U;
    value |= detail::read_chunk(buffer, buffer_bytes, in, chunk_bits) << chunk_start;
    in += chunk_bits;
  }
  return value;
}

constexpr std::int32_t dsdl_read_signed(const std::uint8_t* buffer, std::size_t buffer_bytes, std::size_t bit_offset,
                                        unsigned bit_length) {
  if (bit_length < 1U || bit_length > 32U) return 0;
  const std::uint32_t raw = dsdl_read_unsigned(buffer, buffer_bytes, bit_offset, bit_length);
  if (bit_length == 32U) return static_cast<std::int32_t>(raw);
  const std::uint32_t sign = 1U << (bit_length - 1U);
  // (raw ^ sign) - sign sign-extends without shifting a negative value.
  return static_cast<std::int32_t>(raw ^ sign) - static_cast<std::int32_t>(sign);
}

}  // namespace fc::protocol
