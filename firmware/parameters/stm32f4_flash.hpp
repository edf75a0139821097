// The STM32F405's embedded flash interface (RM0090 Rev 4, section 3 "Embedded Flash memory
// interface"): register layout, the F405's sector map, and the unlock / sector-erase /
// word-program sequences, over a `Bus` so the same code runs against the registers on the
// target and against tests/unit/stm32f4_flash_model.hpp on the host.
//
// Facts used (RM0090 Rev 4):
//  - 3.3 / Table 5: the 1-Mbyte main memory is 12 sectors: 0-3 of 16 KB at 0x0800'0000,
//    4 of 64 KB at 0x0801'0000, 5-11 of 128 KB from 0x0802'0000.
//  - 3.5.1: after reset FLASH_CR is locked (LOCK = 1); writing KEY1 = 0x4567'0123 then
//    KEY2 = 0xCDEF'89AB to FLASH_KEYR unlocks it; a wrong sequence gives a bus error and
//    keeps FLASH_CR locked until the next reset. Setting LOCK locks it again.
//  - 3.5.3 sector erase: check BSY clear; set SER and SNB (the sector number) in FLASH_CR;
//    set STRT; wait for BSY to clear. An erased sector reads all ones.
//  - 3.5.4 programming: check BSY clear; set PG; write the data with the access size of
//    PSIZE (x32: a 32-bit write, 2.7-3.6 V); wait for BSY. "Successive write operations are
//    possible without the need of an erase operation when changing bits from '1' to '0'.
//    Writing '1' requires a Flash memory erase operation." An access of another size than
//    PSIZE is not performed and sets PGPERR; a write crossing a 128-bit row sets PGAERR.
//  - 3.9.4 FLASH_SR (offset 0x0C): EOP bit 0 (only with EOPIE), OPERR bit 1, WRPERR bit 4,
//    PGAERR bit 5, PGPERR bit 6, PGSERR bit 7 (a write to flash while FLASH_CR is not set up
//    for programming), BSY bit 16; the error flags are cleared by writing 1.
//  - 3.9.5 FLASH_CR (offset 0x10): PG bit 0, SER bit 1, MER bit 2, SNB bits 6:3, PSIZE bits
//    9:8 (00 x8, 01 x16, 10 x32, 11 x64), STRT bit 16, EOPIE 24, ERRIE 25, LOCK bit 31.
//  - FLASH_KEYR at offset 0x04; the interface's registers at 0x4002'3C00 (2.3 memory map).
//
// This code never programs a word that is not erased (it checks the blank record first),
// although the hardware would accept it: the store's power-loss argument rests on every
// programmed word having been all ones before (docs/parameters.md).
//
// Blocking (a sector erase takes hundreds of milliseconds to seconds, the datasheet's tERASE):
// only on the ground, disarmed, never from the 1 kHz path. Polls are bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace fc::params::stm32f4 {

inline constexpr std::uint32_t kFlashInterfaceBase = 0x40023C00U;
inline constexpr std::uint32_t kKeyrOffset = 0x04U;
inline constexpr std::uint32_t kSrOffset = 0x0CU;
inline constexpr std::uint32_t kCrOffset = 0x10U;

inline constexpr std::uint32_t kKey1 = 0x45670123U;
inline constexpr std::uint32_t kKey2 = 0xCDEF89ABU;

inline constexpr std::uint32_t kSrEop = 1U << 0;
inline constexpr std::uint32_t kSrOperr = 1U << 1;
inline constexpr std::uint32_t kSrWrperr = 1U << 4;
inline constexpr std::uint32_t kSrPgaerr = 1U << 5;
inline constexpr std::uint32_t kSrPgperr = 1U << 6;
inline constexpr std::uint32_t kSrPgserr = 1U << 7;
inline constexpr std::uint32_t kSrBsy = 1U << 16;
inline constexpr std::uint32_t kSrErrors = kSrOperr | kSrWrperr | kSrPgaerr | kSrPgperr | kSrPgserr;

inline constexpr std::uint32_t kCrPg = 1U << 0;
inline constexpr std::uint32_t kCrSer = 1U << 1;
inline constexpr std::uint32_t kCrMer = 1U << 2;
inline constexpr unsigned kCrSnbShift = 3;
inline constexpr std::uint32_t kCrSnbMask = 0xFU << kCrSnbShift;
inline constexpr unsigned kCrPsizeShift = 8;
inline constexpr std::uint32_t kCrPsizeMask = 3U << kCrPsizeShift;
inline constexpr std::uint32_t kCrPsizeX32 = 2U << kCrPsizeShift;
inline constexpr std::uint32_t kCrStrt = 1U << 16;
inline constexpr std::uint32_t kCrLock = 1U << 31;

inline constexpr std::uint32_t kFlashBase = 0x08000000U;
inline constexpr std::size_t kSectorCount = 12;

struct Sector {
  std::uint32_t address;
  std::uint32_t bytes;
};

/// RM0090 Table 5 (STM32F40x/41x, 1 Mbyte).
inline constexpr std::array<Sector, kSectorCount> kSectors = {{
    {0x08000000U, 16U * 1024U}, {0x08004000U, 16U * 1024U}, {0x08008000U, 16U * 1024U},
    {0x0800C000U, 16U * 1024U}, {0x08010000U, 64U * 1024U}, {0x08020000U, 128U * 1024U},
    {0x08040000U, 128U * 1024U}, {0x08060000U, 128U * 1024U}, {0x08080000U, 128U * 1024U},
    {0x080A0000U, 128U * 1024U}, {0x080C0000U, 128U * 1024U}, {0x080E0000U, 128U * 1024U},
}};

enum class FlashStatus : std::uint8_t {
  kOk,
  kLocked,      ///< FLASH_CR stayed locked after the key sequence (a wrong sequence since reset)
  kBusy,        ///< BSY did not clear within the poll budget
  kError,       ///< an error flag in FLASH_SR after the operation
  kBadSector,   ///< sector number beyond the map
  kVerify,      ///< the word read back is not what was programmed (or the sector is not blank)
};

/// Bus: read_register(offset), write_register(offset, value), read_word(address),
/// write_word(address, value) (a 32-bit AHB write into the flash address space).
template <typename Bus>
class Stm32f4FlashDriver {
 public:
  /// Polls of FLASH_SR before an operation is given up as hung. On the target each poll is
  /// a few cycles: the default (2e8) covers a multi-second erase at 168 MHz.
  explicit Stm32f4FlashDriver(Bus& bus, std::uint32_t max_polls = 200'000'000U) : bus_(bus), max_polls_(max_polls) {}

  FlashStatus unlock() {
    if ((bus_.read_register(kCrOffset) & kCrLock) == 0U) return FlashStatus::kOk;
    bus_.write_register(kKeyrOffset, kKey1);
    bus_.write_register(kKeyrOffset, kKey2);
    return (bus_.read_register(kCrOffset) & kCrLock) == 0U ? FlashStatus::kOk : FlashStatus::kLocked;
  }

  void lock() { bus_.write_register(kCrOffset, kCrLock); }

  FlashStatus erase_sector(std::size_t sector) {
    if (sector >= kSectorCount) return FlashStatus::kBadSector;
    if (FlashStatus s = begin(); s != FlashStatus::kOk) return s;
    const std::uint32_t cr = kCrPsizeX32 | kCrSer | (static_cast<std::uint32_t>(sector) << kCrSnbShift);
    bus_.write_register(kCrOffset, cr);
    bus_.write_register(kCrOffset, cr | kCrStrt);
    const FlashStatus s = finish();
    bus_.write_register(kCrOffset, 0U);  // clears SER and SNB (LOCK stays 0: we are unlocked)
    return s;
  }

  FlashStatus program_word(std::uint32_t address, std::uint32_t value) {
    if (FlashStatus s = begin(); s != FlashStatus::kOk) return s;
    bus_.write_register(kCrOffset, kCrPsizeX32 | kCrPg);
    bus_.write_word(address, value);
    const FlashStatus s = finish();
    bus_.write_register(kCrOffset, 0U);
    if (s != FlashStatus::kOk) return s;
    return bus_.read_word(address) == value ? FlashStatus::kOk : FlashStatus::kVerify;
  }

  std::uint32_t read_word(std::uint32_t address) { return bus_.read_word(address); }

 private:
  /// BSY clear, stale error flags cleared (write 1 to clear: RM0090 3.9.4).
  FlashStatus begin() {
    if (!wait_not_busy()) return FlashStatus::kBusy;
    const std::uint32_t sr = bus_.read_register(kSrOffset);
    if ((sr & (kSrErrors | kSrEop)) != 0U) bus_.write_register(kSrOffset, sr & (kSrErrors | kSrEop));
    if ((bus_.read_register(kCrOffset) & kCrLock) != 0U) return FlashStatus::kLocked;
    return FlashStatus::kOk;
  }
  FlashStatus finish() {
    if (!wait_not_busy()) return FlashStatus::kBusy;
    return (bus_.read_register(kSrOffset) & kSrErrors) != 0U ? FlashStatus::kError : FlashStatus::kOk;
  }
  bool wait_not_busy() {
    for (std::uint32_t i = 0; i < max_polls_; ++i) {
      if ((bus_.read_register(kSrOffset) & kSrBsy) == 0U) return true;
    }
    return false;
  }

  Bus& bus_;
  std::uint32_t max_polls_;
};

}  // namespace fc::params::stm32f4
