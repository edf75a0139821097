// The record the parameter store writes (one per flash sector; fc_node's file holds one):
// header, values, CRC, commit marker. Format and argument: docs/parameters.md.
//
//   0 magic 'PPCF' (0x46435050)    3 parameter count N      5 .. 4+N  values (registry words)
//   1 format version (1)           4 table signature        5+N       CRC-32 of words 0 .. 4+N
//   2 sequence (1, 2, ...)                                  6+N       commit marker 0x3C5AA5C3
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/parameters/parameter_registry.hpp"

namespace fc::params {

inline constexpr std::uint32_t kRecordMagic = 0x46435050U;  // "PPCF" little-endian
inline constexpr std::uint32_t kRecordFormatVersion = 1;
inline constexpr std::uint32_t kCommitMarker = 0x3C5AA5C3U;  // both bit values in every byte
inline constexpr std::size_t kRecordHeaderWords = 5;
inline constexpr std::size_t kRecordWords = kRecordHeaderWords + kParameterCount + 2;

/// Why a copy is not valid (or kValid).
enum class CopyStatus : std::uint8_t {
  kValid,
  kBlank,         ///< the first word is erased: never written, or an erase not yet followed by a write
  kBadMagic,
  kBadVersion,
  kIncompatible,  ///< another parameter count or table signature: written by another firmware
  kBadCrc,        ///< a value or header bit changed after the CRC was computed, or a write cut short
  kNoCommit,      ///< everything else fine but no commit marker: the save was interrupted
};
inline constexpr std::size_t kCopyStatusCount = 7;

/// CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320, init and final XOR all ones) of words as
/// little-endian bytes. Check value: "123456789" -> 0xCBF43926 (tested).
class Crc32 {
 public:
  constexpr void add(std::uint8_t byte) {
    crc_ ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc_ = (crc_ & 1U) != 0U ? (crc_ >> 1U) ^ 0xEDB88320U : crc_ >> 1U;
  }
  constexpr void add_word(std::uint32_t w) {
    for (unsigned shift = 0; shift < 32U; shift += 8U) add(static_cast<std::uint8_t>(w >> shift));
  }
  constexpr std::uint32_t value() const { return ~crc_; }

 private:
  std::uint32_t crc_ = 0xFFFFFFFFU;
};

using Record = std::array<std::uint32_t, kRecordWords>;

/// The record of `values` with this sequence number, commit marker included (the last word).
constexpr Record make_record(const ParameterRegistry::Words& values, std::uint32_t sequence) {
  Record r{};
  r[0] = kRecordMagic;
  r[1] = kRecordFormatVersion;
  r[2] = sequence;
  r[3] = kParameterCount;
  r[4] = parameter_table_signature();
  for (std::size_t i = 0; i < kParameterCount; ++i) r[kRecordHeaderWords + i] = values[i];
  Crc32 crc;
  for (std::size_t i = 0; i < kRecordHeaderWords + kParameterCount; ++i) crc.add_word(r[i]);
  r[kRecordHeaderWords + kParameterCount] = crc.value();
  r[kRecordWords - 1U] = kCommitMarker;
  return r;
}

/// Whether `r` is a valid record of this firmware; when it is, its values and sequence.
constexpr CopyStatus check_record(const Record& r, ParameterRegistry::Words& values, std::uint32_t& sequence) {
  if (r[0] == 0xFFFFFFFFU) return CopyStatus::kBlank;
  if (r[0] != kRecordMagic) return CopyStatus::kBadMagic;
  if (r[1] != kRecordFormatVersion) return CopyStatus::kBadVersion;
  if (r[3] != kParameterCount || r[4] != parameter_table_signature()) return CopyStatus::kIncompatible;
  Crc32 crc;
  for (std::size_t i = 0; i < kRecordHeaderWords + kParameterCount; ++i) crc.add_word(r[i]);
  if (crc.value() != r[kRecordHeaderWords + kParameterCount]) return CopyStatus::kBadCrc;
  if (r[kRecordWords - 1U] != kCommitMarker) return CopyStatus::kNoCommit;
  sequence = r[2];
  for (std::size_t i = 0; i < kParameterCount; ++i) values[i] = r[kRecordHeaderWords + i];
  return CopyStatus::kValid;
}

}  // namespace fc::params
