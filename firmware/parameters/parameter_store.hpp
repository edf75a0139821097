// Two copies of the parameter values in two flash sectors of the STM32F405, each a record
// with a header, a CRC and a commit marker; save writes the sector that does NOT hold the
// newest valid copy, load takes the newest valid copy. docs/parameters.md has the format and
// the power-loss argument; tests/unit/parameter_store_test.cpp cuts the power at every word.
//
// Record (32-bit words from the start of its sector):
//   0 magic 'PPCF' (0x46435050)    3 parameter count N      5 .. 4+N  values (registry words)
//   1 format version (1)           4 table signature        5+N       CRC-32 of words 0 .. 4+N
//   2 sequence (1, 2, ...)                                  6+N       commit marker 0x3C5AA5C3
// A copy is valid when every header field is what this firmware writes, the CRC matches and
// the commit marker is exactly the marker. The marker is programmed last, after every other
// word has been programmed and read back: an interrupted save leaves no marker.
//
// Blocking and not real-time (erase: hundreds of ms to seconds). Only while disarmed: the
// service refuses save and erase while armed (parameter_service.hpp). No heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/parameters/parameter_record.hpp"
#include "firmware/parameters/parameter_registry.hpp"
#include "firmware/parameters/stm32f4_flash.hpp"

namespace fc::params {

enum class LoadResult : std::uint8_t {
  kNewestCopy,      ///< both valid: the one with the higher sequence
  kOnlyValidCopy,   ///< the other copy was not valid (counted per reason)
  kDefaults,        ///< no valid copy: every parameter at its default
};

enum class SaveResult : std::uint8_t { kOk, kUnlockFailed, kEraseFailed, kNotBlank, kProgramFailed };

struct StoreConfig {
  /// Default: the last two 128 KB sectors, so the image only has to end below 0x080C'0000
  /// (no hole in the middle of the linker's flash region). Sectors 1 and 2 (16 KB) erase
  /// faster but need the image to skip them; the choice is the image's (docs/parameters.md).
  std::size_t sector_a = 10;
  std::size_t sector_b = 11;
  /// FLASH_SR polls before an operation counts as hung (Stm32f4FlashDriver).
  std::uint32_t max_busy_polls = 200'000'000U;
};

struct StoreCounters {
  std::uint32_t loads = 0;
  std::uint32_t loaded_defaults = 0;   ///< no valid copy at load
  std::uint32_t loaded_single = 0;     ///< one copy valid, the other not
  std::array<std::uint32_t, kCopyStatusCount> copy_status{};  ///< per copy examined at load, per status
  std::uint32_t saves = 0;
  std::uint32_t save_failures = 0;
  std::uint32_t erases = 0;
  std::uint32_t erase_failures = 0;
};

template <typename Bus>
class ParameterStore {
 public:
  explicit ParameterStore(Bus& bus, StoreConfig config = {}) : driver_(bus, config.max_busy_polls), config_(config) {}

  /// Reads both copies and puts the newest valid one into the registry (defaults if none).
  LoadResult load(ParameterRegistry& registry) {
    ++counters_.loads;
    ParameterRegistry::Words words_a{}, words_b{};
    std::uint32_t seq_a = 0, seq_b = 0;
    const CopyStatus a = read_copy(config_.sector_a, words_a, seq_a);
    const CopyStatus b = read_copy(config_.sector_b, words_b, seq_b);
    ++counters_.copy_status[static_cast<std::size_t>(a)];
    ++counters_.copy_status[static_cast<std::size_t>(b)];
    const bool va = a == CopyStatus::kValid;
    const bool vb = b == CopyStatus::kValid;
    if (!va && !vb) {
      registry.reset_to_defaults();
      newest_ = Newest::kNone;
      newest_sequence_ = 0;
      ++counters_.loaded_defaults;
      return LoadResult::kDefaults;
    }
    const bool take_a = va && (!vb || seq_a >= seq_b);
    registry.reset_to_defaults();
    registry.load_words(take_a ? words_a : words_b);
    newest_ = take_a ? Newest::kA : Newest::kB;
    newest_sequence_ = take_a ? seq_a : seq_b;
    if (va && vb) return LoadResult::kNewestCopy;
    ++counters_.loaded_single;
    return LoadResult::kOnlyValidCopy;
  }

  /// Writes the registry's values as a new copy into the sector not holding the newest valid
  /// copy. Call load() once first (it finds which that is; without it, sector A is written).
  SaveResult save(const ParameterRegistry& registry) {
    ++counters_.saves;
    const std::size_t target = newest_ == Newest::kA ? config_.sector_b : config_.sector_a;
    const SaveResult r = write_copy(target, registry.words(), newest_sequence_ + 1U);
    if (r != SaveResult::kOk) {
      ++counters_.save_failures;
      // The target no longer holds a valid copy (erased or half-written): the newest valid
      // one is where it was, so the next save writes the same target again.
      return r;
    }
    newest_ = target == config_.sector_a ? Newest::kA : Newest::kB;
    newest_sequence_ += 1U;
    return r;
  }

  /// ExecuteOpcode ERASE: both copies erased; the next load (restart) gives the defaults.
  SaveResult erase() {
    ++counters_.erases;
    SaveResult r = SaveResult::kOk;
    if (driver_.unlock() != stm32f4::FlashStatus::kOk) {
      r = SaveResult::kUnlockFailed;
    } else if (driver_.erase_sector(config_.sector_a) != stm32f4::FlashStatus::kOk ||
               driver_.erase_sector(config_.sector_b) != stm32f4::FlashStatus::kOk) {
      r = SaveResult::kEraseFailed;
    }
    driver_.lock();
    if (r != SaveResult::kOk) ++counters_.erase_failures;
    newest_ = Newest::kNone;
    newest_sequence_ = 0;
    return r;
  }

  /// Reads one copy without changing anything (load's judgement, for tests and diagnostics).
  CopyStatus inspect(std::size_t sector, std::uint32_t& sequence) {
    ParameterRegistry::Words words{};
    return read_copy(sector, words, sequence);
  }

  const StoreCounters& counters() const { return counters_; }
  std::uint32_t newest_sequence() const { return newest_sequence_; }

 private:
  enum class Newest : std::uint8_t { kNone, kA, kB };

  std::uint32_t address(std::size_t sector, std::size_t word) const {
    return stm32f4::kSectors[sector].address + static_cast<std::uint32_t>(word * 4U);
  }

  CopyStatus read_copy(std::size_t sector, ParameterRegistry::Words& words, std::uint32_t& sequence) {
    Record record{};
    for (std::size_t i = 0; i < kRecordWords; ++i) record[i] = driver_.read_word(address(sector, i));
    return check_record(record, words, sequence);
  }

  SaveResult write_copy(std::size_t sector, const ParameterRegistry::Words& values, std::uint32_t sequence) {
    using stm32f4::FlashStatus;
    if (driver_.unlock() != FlashStatus::kOk) {
      driver_.lock();
      return SaveResult::kUnlockFailed;
    }
    const SaveResult r = write_unlocked(sector, values, sequence);
    driver_.lock();
    return r;
  }

  SaveResult write_unlocked(std::size_t sector, const ParameterRegistry::Words& values, std::uint32_t sequence) {
    using stm32f4::FlashStatus;
    if (driver_.erase_sector(sector) != FlashStatus::kOk) return SaveResult::kEraseFailed;
    // Every word is programmed only from all ones (the power-loss argument needs it).
    for (std::size_t i = 0; i < kRecordWords; ++i) {
      if (driver_.read_word(address(sector, i)) != 0xFFFFFFFFU) return SaveResult::kNotBlank;
    }
    const Record record = make_record(values, sequence);
    // program_word reads every word back: the commit marker (the last word) follows only a
    // verified body.
    for (std::size_t i = 0; i < kRecordWords; ++i) {
      if (driver_.program_word(address(sector, i), record[i]) != FlashStatus::kOk) return SaveResult::kProgramFailed;
    }
    return SaveResult::kOk;
  }

  stm32f4::Stm32f4FlashDriver<Bus> driver_;
  StoreConfig config_;
  StoreCounters counters_{};
  Newest newest_ = Newest::kNone;
  std::uint32_t newest_sequence_ = 0;
};

}  // namespace fc::params
