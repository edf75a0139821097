// The transfer CRC of DroneCAN multi-frame transfers: CRC-16-CCITT-FALSE (poly 0x1021,
// init 0xFFFF, no reflection, no final XOR), computed over the 64-bit data type signature
// (little-endian bytes) and then the payload. It travels little-endian in the first two
// bytes of the first frame. Folding the signature in means a receiver with a different
// definition of the type rejects the transfer instead of misreading it.
//
// Table-driven (detail::kCrcTable); a receiver starts from its data type's constant seed.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fc::protocol {

namespace detail {
/// CRC-16/CCITT-FALSE (poly 0x1021) of every byte value, built at compile time: one table
/// look-up per byte instead of eight shift-and-xor steps (the 1 kHz interrupt checks 27
/// bytes per state transfer; measured on the Cortex-M4F: see docs/target.md).
struct CrcTable {
  std::uint16_t entries[256];
};
constexpr CrcTable make_crc_table() {
  CrcTable t{};
  for (unsigned byte = 0; byte < 256U; ++byte) {
    unsigned v = byte << 8U;
    for (int bit = 0; bit < 8; ++bit) v = ((v & 0x8000U) != 0U ? (v << 1U) ^ 0x1021U : v << 1U) & 0xFFFFU;
    t.entries[byte] = static_cast<std::uint16_t>(v);
  }
  return t;
}
inline constexpr CrcTable kCrcTable = make_crc_table();
}  // namespace detail

class TransferCrc {
 public:
  constexpr void add(std::uint8_t byte) {
    const unsigned index = ((static_cast<unsigned>(value_) >> 8U) ^ byte) & 0xFFU;
    value_ = static_cast<std::uint16_t>((static_cast<unsigned>(value_) << 8U) ^ detail::kCrcTable.entries[index]);
  }

  constexpr void add(const std::uint8_t* bytes, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) add(bytes[i]);
  }

  /// The data type signature, least significant byte first (as libcanard does).
  constexpr void add_signature(std::uint64_t signature) {
    for (int shift = 0; shift < 64; shift += 8) add(static_cast<std::uint8_t>(signature >> shift));
  }

  constexpr std::uint16_t value() const { return value_; }

 private:
  std::uint16_t value_ = 0xFFFFU;
};

/// Plain CRC-16-CCITT-FALSE of a byte string (check value: "123456789" -> 0x29B1).
constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* bytes, std::size_t count) {
  TransferCrc crc;
  crc.add(bytes, count);
  return crc.value();
}

/// The CRC state after a data type signature: a constant of the data type, so a receiver
/// that holds it as `constexpr` adds only the payload per transfer (the signature's eight
/// steps with 64-bit shifts cost about 100 instructions per transfer on the Cortex-M4F,
/// docs/target.md "The flight application's 1 ms").
constexpr TransferCrc transfer_crc_seed(std::uint64_t data_type_signature) {
  TransferCrc crc;
  crc.add_signature(data_type_signature);
  return crc;
}

/// The CRC of a payload continued from a seed (transfer_crc_seed()).
constexpr std::uint16_t transfer_crc_from_seed(TransferCrc seed, const std::uint8_t* payload, std::size_t count) {
  seed.add(payload, count);
  return seed.value();
}

/// The CRC a multi-frame transfer of this data type and payload carries.
constexpr std::uint16_t transfer_crc(std::uint64_t data_type_signature, const std::uint8_t* payload,
                                     std::size_t count) {
  return transfer_crc_from_seed(transfer_crc_seed(data_type_signature), payload, count);
}

}  // namespace fc::protocol
