// A host model of the STM32F405's flash interface, as RM0090 Rev 4 section 3 describes it,
// for testing the parameter store (firmware/parameters/parameter_store.hpp) without the chip
// (QEMU 7.2 models this part's flash as ROM without its controller).
//
// Modelled (RM0090 Rev 4): the 12 sectors of Table 5; FLASH_CR locked after reset, unlocked
// only by KEY1 then KEY2 in FLASH_KEYR, any other write to FLASH_KEYR while locked a bus error
// that keeps it locked until reset (3.5.1); FLASH_CR ignores writes while locked; sector erase
// by SER + SNB + STRT sets the sector to all ones (3.5.3); a 32-bit write into flash with
// PG set and PSIZE = x32 programs the word, clearing bits only (3.5.4: writing '1' needs an
// erase); PG not set -> PGSERR, PSIZE not x32 -> PGPERR, unaligned -> PGAERR (stricter: the chip only
// flags a write crossing a 128-bit row), write not
// performed (3.5.4 "Programming errors", 3.9.4); BSY set for a number of FLASH_SR polls
// while an operation runs; EOP only with EOPIE; error flags cleared by writing 1.
//
// Stricter than the chip (model-only counters, never a hardware flag): programming a word
// that is not all ones (the hardware allows it when it only clears bits; the store's
// power-loss argument assumes it never happens), CR written or flash read while BSY (the
// chip stalls the bus), a KEYR write while unlocked.
//
// Power loss: cut_power_at(k, effect) makes operation k (0-based count of erases and
// programs since construction) the last: it takes `effect` (nothing, a pseudo-random part of
// it, all of it) and the chip is then dead: BSY stays set, every write is ignored. A
// restart is a new model over the same memory (restarted()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "firmware/parameters/stm32f4_flash.hpp"

namespace flash_model {

namespace f4 = fc::params::stm32f4;

enum class CutEffect { kNothing, kPartial, kComplete };

class Stm32f4FlashModel {
 public:
  static constexpr std::uint32_t kFlashBytes = 1024U * 1024U;

  Stm32f4FlashModel() : memory_(kFlashBytes / 4U, 0xFFFFFFFFU) {}

  /// A power cycle: the same flash contents, the interface in its reset state.
  Stm32f4FlashModel restarted() const {
    Stm32f4FlashModel m;
    m.memory_ = memory_;
    return m;
  }

  void cut_power_at(std::uint64_t operation, CutEffect effect, std::uint32_t seed = 1) {
    cut_at_ = operation;
    cut_effect_ = effect;
    prng_ = seed | 1U;
  }

  // --- Bus -------------------------------------------------------------------------------
  std::uint32_t read_register(std::uint32_t offset) {
    if (offset == f4::kSrOffset) {
      if (busy_polls_left_ > 0 && !dead_ && --busy_polls_left_ == 0) complete_operation();
      return sr_ | (busy() ? f4::kSrBsy : 0U);
    }
    if (offset == f4::kCrOffset) return cr_;
    return 0;
  }

  void write_register(std::uint32_t offset, std::uint32_t value) {
    if (dead_) return;
    if (offset == f4::kKeyrOffset) {
      if ((cr_ & f4::kCrLock) == 0U) {
        ++keyr_writes_while_unlocked;
        return;
      }
      if (key_sequence_broken_) {
        ++bus_errors;
        return;
      }
      if (key_step_ == 0 && value == f4::kKey1) {
        key_step_ = 1;
      } else if (key_step_ == 1 && value == f4::kKey2) {
        key_step_ = 0;
        cr_ &= ~f4::kCrLock;
      } else {
        ++bus_errors;  // RM0090 3.5.1: bus error, FLASH_CR locked until the next reset
        key_sequence_broken_ = true;
      }
      return;
    }
    if (offset == f4::kSrOffset) {
      sr_ &= ~(value & (f4::kSrErrors | f4::kSrEop));
      return;
    }
    if (offset == f4::kCrOffset) {
      if ((cr_ & f4::kCrLock) != 0U) {
        ++cr_writes_while_locked;
        return;
      }
      if (busy()) {
        ++cr_writes_while_busy;
        return;
      }
      cr_ = value & ~f4::kCrStrt;
      if ((value & f4::kCrStrt) != 0U) start_erase(value);
      return;
    }
  }

  std::uint32_t read_word(std::uint32_t address) {
    if (busy()) ++reads_while_busy;
    const std::size_t i = index(address);
    return i < memory_.size() ? memory_[i] : 0U;
  }

  void write_word(std::uint32_t address, std::uint32_t value) {
    if (dead_) return;
    if (busy()) {
      ++writes_while_busy;
      return;
    }
    if ((cr_ & f4::kCrPg) == 0U || (cr_ & f4::kCrLock) != 0U) {
      sr_ |= f4::kSrPgserr;
      return;
    }
    if ((cr_ & f4::kCrPsizeMask) != f4::kCrPsizeX32) {
      sr_ |= f4::kSrPgperr;
      return;
    }
    if (address % 4U != 0U || index(address) >= memory_.size()) {
      sr_ |= f4::kSrPgaerr;
      return;
    }
    pending_ = Pending{Pending::kProgram, index(address), value, 0};
    begin_operation();
  }

  // --- Inspection ------------------------------------------------------------------------
  std::uint32_t& word_at(std::uint32_t address) { return memory_[index(address)]; }
  std::uint64_t operations() const { return operations_; }
  bool dead() const { return dead_; }
  bool locked() const { return (cr_ & f4::kCrLock) != 0U; }

  std::uint32_t bus_errors = 0;
  std::uint32_t cr_writes_while_locked = 0;
  std::uint32_t cr_writes_while_busy = 0;
  std::uint32_t writes_while_busy = 0;
  std::uint32_t reads_while_busy = 0;
  std::uint32_t keyr_writes_while_unlocked = 0;
  std::uint32_t overprogrammed_words = 0;  ///< programs of a word that was not all ones
  std::uint32_t erases = 0;
  std::uint32_t programs = 0;
  /// FLASH_SR polls an operation keeps BSY set (any value >= 1; the chip's time is not modelled).
  std::uint32_t busy_polls = 3;

 private:
  struct Pending {
    enum Kind { kNone, kErase, kProgram } kind = kNone;
    std::size_t word = 0;
    std::uint32_t value = 0;
    std::size_t sector = 0;
  };

  static std::size_t index(std::uint32_t address) {
    return address >= f4::kFlashBase ? (address - f4::kFlashBase) / 4U : ~std::size_t{0};
  }
  bool busy() const { return pending_.kind != Pending::kNone; }

  void start_erase(std::uint32_t cr) {
    if ((cr & f4::kCrSer) == 0U || (cr & f4::kCrMer) != 0U) return;  // RM0090 3.5.3 note: SER with MER: nothing
    const std::size_t sector = (cr & f4::kCrSnbMask) >> f4::kCrSnbShift;
    if (sector >= f4::kSectorCount) {
      sr_ |= f4::kSrPgserr;  // not a sector of this part (the driver never asks)
      return;
    }
    pending_ = Pending{Pending::kErase, 0, 0, sector};
    begin_operation();
  }

  void begin_operation() {
    const std::uint64_t n = operations_++;
    if (n == cut_at_) {
      apply(cut_effect_);
      pending_ = Pending{};
      dead_ = true;
      pending_.kind = Pending::kErase;  // BSY stays set: the CPU never sees the end
      return;
    }
    busy_polls_left_ = busy_polls;
  }

  void complete_operation() {
    apply(CutEffect::kComplete);
    pending_ = Pending{};
    if ((cr_ & (1U << 24)) != 0U) sr_ |= f4::kSrEop;  // EOP only with EOPIE
  }

  std::uint32_t next_random() {
    prng_ ^= prng_ << 13;
    prng_ ^= prng_ >> 17;
    prng_ ^= prng_ << 5;
    return prng_;
  }

  void apply(CutEffect effect) {
    if (effect == CutEffect::kNothing) return;
    const bool partial = effect == CutEffect::kPartial;
    if (pending_.kind == Pending::kProgram) {
      ++programs;
      std::uint32_t& w = memory_[pending_.word];
      if (w != 0xFFFFFFFFU) ++overprogrammed_words;
      // Programming moves bits from 1 to 0 only; cut short, some of them have not moved.
      const std::uint32_t not_yet = partial ? next_random() : 0U;
      w &= pending_.value | not_yet;
    } else if (pending_.kind == Pending::kErase) {
      ++erases;
      const f4::Sector s = f4::kSectors[pending_.sector];
      const std::size_t first = index(s.address);
      for (std::size_t i = first; i < first + s.bytes / 4U; ++i) {
        // Erasing moves bits from 0 to 1 only; cut short, some of them have not moved.
        memory_[i] |= partial ? next_random() : 0xFFFFFFFFU;
      }
    }
  }

  std::vector<std::uint32_t> memory_;
  std::uint32_t cr_ = f4::kCrLock;  // reset value 0x8000'0000 (RM0090 3.9.5)
  std::uint32_t sr_ = 0;
  int key_step_ = 0;
  bool key_sequence_broken_ = false;
  Pending pending_{};
  std::uint32_t busy_polls_left_ = 0;
  std::uint64_t operations_ = 0;
  std::uint64_t cut_at_ = ~std::uint64_t{0};
  CutEffect cut_effect_ = CutEffect::kNothing;
  std::uint32_t prng_ = 1;
  bool dead_ = false;
};

}  // namespace flash_model
