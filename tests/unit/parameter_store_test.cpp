// The flash parameter store against the RM0090 model of the STM32F405's flash interface
// (stm32f4_flash_model.hpp): the model's own facts first, then the store's: round trip,
// restart, a save cut at every flash operation with every effect (nothing / part / all of
// the cut operation), bit flips in either copy, both copies bad.
#include <gtest/gtest.h>

#include <cstring>

#include "firmware/parameters/parameter_store.hpp"
#include "tests/unit/stm32f4_flash_model.hpp"

namespace {

using flash_model::CutEffect;
using flash_model::Stm32f4FlashModel;
using fc::params::CopyStatus;
using fc::params::LoadResult;
using fc::params::ParameterId;
using fc::params::ParameterRegistry;
using fc::params::ParameterStore;
using fc::params::ParameterValue;
using fc::params::SaveResult;
using fc::params::SetResult;
namespace f4 = fc::params::stm32f4;

constexpr fc::params::StoreConfig kConfig{10, 11, 1000};  // few polls: a dead chip fails fast

// --- The model (RM0090 facts) -------------------------------------------------------------

TEST(Stm32f4FlashModel, SectorMapIsTheF405sOneMegabyte) {
  std::uint32_t expected = f4::kFlashBase;
  std::uint32_t total = 0;
  for (const f4::Sector& s : f4::kSectors) {
    EXPECT_EQ(s.address, expected);
    expected += s.bytes;
    total += s.bytes;
  }
  EXPECT_EQ(total, 1024U * 1024U);
  EXPECT_EQ(f4::kSectors[4].bytes, 64U * 1024U);
  EXPECT_EQ(f4::kSectors[11].address, 0x080E0000U);
}

TEST(Stm32f4FlashModel, ControlRegisterUnlocksOnlyWithKey1ThenKey2) {
  Stm32f4FlashModel m;
  EXPECT_TRUE(m.locked());
  m.write_register(f4::kCrOffset, f4::kCrPg);  // ignored while locked
  EXPECT_EQ(m.read_register(f4::kCrOffset), f4::kCrLock);
  m.write_register(f4::kKeyrOffset, f4::kKey1);
  m.write_register(f4::kKeyrOffset, f4::kKey2);
  EXPECT_FALSE(m.locked());
  m.write_register(f4::kCrOffset, f4::kCrLock);
  EXPECT_TRUE(m.locked());
}

TEST(Stm32f4FlashModel, AWrongKeyLocksUntilReset) {
  Stm32f4FlashModel m;
  m.write_register(f4::kKeyrOffset, f4::kKey2);  // wrong order
  m.write_register(f4::kKeyrOffset, f4::kKey1);
  m.write_register(f4::kKeyrOffset, f4::kKey2);
  EXPECT_TRUE(m.locked());
  EXPECT_GE(m.bus_errors, 1U);
  f4::Stm32f4FlashDriver driver(m, 100);
  EXPECT_EQ(driver.unlock(), f4::FlashStatus::kLocked);
  Stm32f4FlashModel after_reset = m.restarted();
  f4::Stm32f4FlashDriver driver2(after_reset, 100);
  EXPECT_EQ(driver2.unlock(), f4::FlashStatus::kOk);
}

TEST(Stm32f4FlashModel, ProgrammingClearsBitsOnlyAndEraseSetsExactlyOneSector) {
  Stm32f4FlashModel m;
  f4::Stm32f4FlashDriver d(m, 100);
  ASSERT_EQ(d.unlock(), f4::FlashStatus::kOk);
  const std::uint32_t a = f4::kSectors[4].address;
  ASSERT_EQ(d.program_word(a, 0xFFFF0000U), f4::FlashStatus::kOk);
  // A second program ANDs: 1s cannot come back without an erase; the driver's read-back sees it.
  EXPECT_EQ(d.program_word(a, 0x00FFFFFFU), f4::FlashStatus::kVerify);
  EXPECT_EQ(m.word_at(a), 0x00FF0000U);
  EXPECT_EQ(m.overprogrammed_words, 1U);
  ASSERT_EQ(d.program_word(f4::kSectors[3].address + f4::kSectors[3].bytes - 4U, 0U), f4::FlashStatus::kOk);
  ASSERT_EQ(d.program_word(f4::kSectors[5].address, 0U), f4::FlashStatus::kOk);
  ASSERT_EQ(d.program_word(a + f4::kSectors[4].bytes - 4U, 0x12345678U), f4::FlashStatus::kOk);
  ASSERT_EQ(d.erase_sector(4), f4::FlashStatus::kOk);
  EXPECT_EQ(m.word_at(a), 0xFFFFFFFFU);
  EXPECT_EQ(m.word_at(a + f4::kSectors[4].bytes - 4U), 0xFFFFFFFFU);
  EXPECT_EQ(m.word_at(f4::kSectors[3].address + f4::kSectors[3].bytes - 4U), 0U);  // neighbours untouched
  EXPECT_EQ(m.word_at(f4::kSectors[5].address), 0U);
}

TEST(Stm32f4FlashModel, WriteWithoutPgIsASequenceErrorAndWrongPsizeAParallelismError) {
  Stm32f4FlashModel m;
  f4::Stm32f4FlashDriver d(m, 100);
  ASSERT_EQ(d.unlock(), f4::FlashStatus::kOk);
  const std::uint32_t a = f4::kSectors[1].address;
  m.write_word(a, 0U);  // PG not set
  EXPECT_NE(m.read_register(f4::kSrOffset) & f4::kSrPgserr, 0U);
  EXPECT_EQ(m.word_at(a), 0xFFFFFFFFU);
  m.write_register(f4::kSrOffset, f4::kSrPgserr);  // write 1 to clear
  EXPECT_EQ(m.read_register(f4::kSrOffset) & f4::kSrErrors, 0U);
  m.write_register(f4::kCrOffset, f4::kCrPg);  // PSIZE x8 with a 32-bit access
  m.write_word(a, 0U);
  EXPECT_NE(m.read_register(f4::kSrOffset) & f4::kSrPgperr, 0U);
  EXPECT_EQ(m.word_at(a), 0xFFFFFFFFU);
  // The driver clears stale flags before its own operation and succeeds.
  EXPECT_EQ(d.program_word(a, 0xA5A5A5A5U), f4::FlashStatus::kOk);
  EXPECT_EQ(m.word_at(a), 0xA5A5A5A5U);
}

// --- The store ----------------------------------------------------------------------------

ParameterRegistry::Words values_with(float kp_x, float hold_s, bool average) {
  ParameterRegistry r;
  EXPECT_EQ(r.set(ParameterId::kPositionKpX, ParameterValue::of_real(kp_x)), SetResult::kOk);
  EXPECT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(hold_s)), SetResult::kOk);
  EXPECT_EQ(r.set(ParameterId::kAverageVelocity, ParameterValue::of_boolean(average)), SetResult::kOk);
  return r.words();
}

ParameterRegistry::Words defaults() { return ParameterRegistry{}.words(); }

/// Saves `words` through a fresh store over `flash` (after its load, as at start-up).
SaveResult save_through(Stm32f4FlashModel& flash, const ParameterRegistry::Words& words) {
  ParameterStore store(flash, kConfig);
  ParameterRegistry r;
  store.load(r);
  r.load_words(words);
  return store.save(r);
}

ParameterRegistry::Words load_after_restart(const Stm32f4FlashModel& flash, LoadResult* result = nullptr) {
  Stm32f4FlashModel rebooted = flash.restarted();
  ParameterStore store(rebooted, kConfig);
  ParameterRegistry r;
  const LoadResult lr = store.load(r);
  if (result != nullptr) *result = lr;
  return r.words();
}

TEST(ParameterStore, BlankFlashGivesDefaultsAndCountsIt) {
  Stm32f4FlashModel flash;
  ParameterStore store(flash, kConfig);
  ParameterRegistry r;
  r.set(ParameterId::kPositionKpX, ParameterValue::of_real(7.0F));
  EXPECT_EQ(store.load(r), LoadResult::kDefaults);
  EXPECT_EQ(r.words(), defaults());
  EXPECT_EQ(store.counters().loaded_defaults, 1U);
  EXPECT_EQ(store.counters().copy_status[static_cast<std::size_t>(CopyStatus::kBlank)], 2U);
}

TEST(ParameterStore, SavedValuesAreReadBackAfterARestartAndCopiesAlternate) {
  Stm32f4FlashModel flash;
  const auto v1 = values_with(5.0F, 20.0F, false);
  const auto v2 = values_with(6.5F, 30.0F, true);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);
  LoadResult lr{};
  EXPECT_EQ(load_after_restart(flash, &lr), v1);
  EXPECT_EQ(lr, LoadResult::kOnlyValidCopy);
  ASSERT_EQ(save_through(flash, v2), SaveResult::kOk);
  EXPECT_EQ(load_after_restart(flash, &lr), v2);
  EXPECT_EQ(lr, LoadResult::kNewestCopy);
  // Both sectors now hold a copy, sequences 1 and 2; the next save replaces the older (1).
  Stm32f4FlashModel probe = flash.restarted();
  ParameterStore store(probe, kConfig);
  std::uint32_t seq_a = 0, seq_b = 0;
  EXPECT_EQ(store.inspect(10, seq_a), CopyStatus::kValid);
  EXPECT_EQ(store.inspect(11, seq_b), CopyStatus::kValid);
  EXPECT_EQ(seq_a, 1U);
  EXPECT_EQ(seq_b, 2U);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);
  Stm32f4FlashModel probe2 = flash.restarted();
  ParameterStore store2(probe2, kConfig);
  EXPECT_EQ(store2.inspect(10, seq_a), CopyStatus::kValid);
  EXPECT_EQ(seq_a, 3U);
  EXPECT_EQ(load_after_restart(flash), v1);
  // Every word the store programmed was erased before (the model checks each).
  EXPECT_EQ(flash.overprogrammed_words, 0U);
  EXPECT_EQ(flash.cr_writes_while_busy + flash.writes_while_busy + flash.reads_while_busy + flash.bus_errors, 0U);
  EXPECT_TRUE(flash.locked());  // the store locks FLASH_CR after itself
}

/// Cuts the power at every operation of one save, with every effect, and restarts.
void expect_every_cut_keeps_previous(const Stm32f4FlashModel& before, const ParameterRegistry::Words& previous,
                                     const ParameterRegistry::Words& next) {
  // The operations one save takes: 1 erase + every word of the record.
  Stm32f4FlashModel counting = before.restarted();
  const std::uint64_t start = counting.operations();
  ASSERT_EQ(save_through(counting, next), SaveResult::kOk);
  const std::uint64_t ops = counting.operations() - start;
  ASSERT_EQ(ops, 1U + fc::params::kRecordWords);

  int new_copies = 0;
  for (std::uint64_t k = 0; k < ops; ++k) {
    for (const CutEffect effect : {CutEffect::kNothing, CutEffect::kPartial, CutEffect::kComplete}) {
      SCOPED_TRACE(testing::Message() << "cut at operation " << k << " effect " << static_cast<int>(effect));
      Stm32f4FlashModel flash = before.restarted();
      flash.cut_power_at(k, effect, static_cast<std::uint32_t>(k * 3 + 7));
      EXPECT_NE(save_through(flash, next), SaveResult::kOk);
      ASSERT_TRUE(flash.dead());
      LoadResult lr{};
      const auto loaded = load_after_restart(flash, &lr);
      // The commit marker is the last operation: only its complete programming makes the new
      // copy valid. Every other cut leaves the previous values.
      const bool marker_done = k + 1 == ops && effect == CutEffect::kComplete;
      if (marker_done) {
        EXPECT_EQ(loaded, next);
        ++new_copies;
      } else {
        EXPECT_EQ(loaded, previous);
      }
    }
  }
  EXPECT_EQ(new_copies, 1);
}

TEST(ParameterStore, PowerLossAtEveryWordOfTheFirstSaveLeavesTheDefaults) {
  const Stm32f4FlashModel blank;
  expect_every_cut_keeps_previous(blank, defaults(), values_with(5.0F, 20.0F, false));
}

TEST(ParameterStore, PowerLossAtEveryWordIntoABlankSectorLeavesThePreviousCopy) {
  Stm32f4FlashModel flash;
  const auto v1 = values_with(5.0F, 20.0F, false);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);
  expect_every_cut_keeps_previous(flash, v1, values_with(6.5F, 30.0F, true));
}

TEST(ParameterStore, PowerLossAtEveryWordOverTheOlderCopyLeavesTheNewerOne) {
  Stm32f4FlashModel flash;
  const auto v1 = values_with(5.0F, 20.0F, false);
  const auto v2 = values_with(6.5F, 30.0F, true);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);
  ASSERT_EQ(save_through(flash, v2), SaveResult::kOk);
  // The third save erases the sector of v1: a cut anywhere must give v2, never v1.
  expect_every_cut_keeps_previous(flash, v2, values_with(1.5F, 12.0F, true));
}

TEST(ParameterStore, AFailedSaveIsRetriedIntoTheSameSectorAndSucceeds) {
  Stm32f4FlashModel flash;
  const auto v1 = values_with(5.0F, 20.0F, false);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);
  Stm32f4FlashModel cut = flash.restarted();
  cut.cut_power_at(40, CutEffect::kPartial);
  EXPECT_NE(save_through(cut, values_with(6.5F, 30.0F, true)), SaveResult::kOk);
  Stm32f4FlashModel rebooted = cut.restarted();
  const auto v3 = values_with(2.0F, 15.0F, true);
  ASSERT_EQ(save_through(rebooted, v3), SaveResult::kOk);
  EXPECT_EQ(load_after_restart(rebooted), v3);
  EXPECT_EQ(rebooted.overprogrammed_words, 0U);
}

class BitFlip : public testing::TestWithParam<std::size_t> {};

TEST_P(BitFlip, InTheNewestCopyIsDetectedAndTheOtherUsed) {
  Stm32f4FlashModel flash;
  const auto v1 = values_with(5.0F, 20.0F, false);
  const auto v2 = values_with(6.5F, 30.0F, true);
  ASSERT_EQ(save_through(flash, v1), SaveResult::kOk);  // sector 10
  ASSERT_EQ(save_through(flash, v2), SaveResult::kOk);  // sector 11, newest
  const std::size_t word = GetParam();
  for (const std::uint32_t bit : {0U, 13U, 31U}) {
    Stm32f4FlashModel corrupted = flash.restarted();
    corrupted.word_at(f4::kSectors[11].address + static_cast<std::uint32_t>(word * 4U)) ^= 1U << bit;
    Stm32f4FlashModel rebooted = corrupted.restarted();
    ParameterStore store(rebooted, kConfig);
    ParameterRegistry r;
    EXPECT_EQ(store.load(r), LoadResult::kOnlyValidCopy) << "word " << word << " bit " << bit;
    EXPECT_EQ(r.words(), v1) << "word " << word << " bit " << bit;
    EXPECT_EQ(store.counters().loaded_single, 1U);
  }
}

// Every header word, a value, the CRC and the commit marker.
INSTANTIATE_TEST_SUITE_P(EveryPartOfTheRecord, BitFlip,
                         testing::Values(0U, 1U, 2U, 3U, 4U, 5U, 5U + fc::params::kParameterCount / 2U,
                                         5U + fc::params::kParameterCount, 6U + fc::params::kParameterCount));

TEST(ParameterStore, ABitFlipInTheOlderCopyLeavesTheNewest) {
  Stm32f4FlashModel flash;
  const auto v2 = values_with(6.5F, 30.0F, true);
  ASSERT_EQ(save_through(flash, values_with(5.0F, 20.0F, false)), SaveResult::kOk);
  ASSERT_EQ(save_through(flash, v2), SaveResult::kOk);
  flash.word_at(f4::kSectors[10].address + 4U * 7U) ^= 1U << 9;
  Stm32f4FlashModel rebooted = flash.restarted();
  ParameterStore store(rebooted, kConfig);
  ParameterRegistry r;
  EXPECT_EQ(store.load(r), LoadResult::kOnlyValidCopy);
  EXPECT_EQ(r.words(), v2);
  EXPECT_EQ(store.counters().copy_status[static_cast<std::size_t>(CopyStatus::kBadCrc)], 1U);
}

TEST(ParameterStore, BothCopiesBadGiveTheDefaultsAndACounter) {
  Stm32f4FlashModel flash;
  ASSERT_EQ(save_through(flash, values_with(5.0F, 20.0F, false)), SaveResult::kOk);
  ASSERT_EQ(save_through(flash, values_with(6.5F, 30.0F, true)), SaveResult::kOk);
  flash.word_at(f4::kSectors[10].address + 4U * 6U) ^= 1U << 3;   // a value of copy A
  flash.word_at(f4::kSectors[11].address + 4U * 1U) ^= 1U << 0;   // the version of copy B
  Stm32f4FlashModel rebooted = flash.restarted();
  ParameterStore store(rebooted, kConfig);
  ParameterRegistry r;
  EXPECT_EQ(store.load(r), LoadResult::kDefaults);
  EXPECT_EQ(r.words(), defaults());
  EXPECT_EQ(store.counters().loaded_defaults, 1U);
  EXPECT_EQ(store.counters().copy_status[static_cast<std::size_t>(CopyStatus::kBadCrc)], 1U);
  EXPECT_EQ(store.counters().copy_status[static_cast<std::size_t>(CopyStatus::kBadVersion)], 1U);
}

TEST(ParameterStore, ACopyOfAnotherParameterTableIsNotRead) {
  Stm32f4FlashModel flash;
  ASSERT_EQ(save_through(flash, values_with(5.0F, 20.0F, false)), SaveResult::kOk);
  // Another firmware's table: a different signature, with a CRC that matches it.
  const std::uint32_t base = f4::kSectors[10].address;
  flash.word_at(base + 16U) ^= 0x1U;
  fc::params::Crc32 crc;
  for (std::size_t i = 0; i < fc::params::kRecordHeaderWords + fc::params::kParameterCount; ++i) {
    crc.add_word(flash.word_at(base + static_cast<std::uint32_t>(4U * i)));
  }
  flash.word_at(base + static_cast<std::uint32_t>(4U * (fc::params::kRecordHeaderWords + fc::params::kParameterCount))) =
      crc.value();
  Stm32f4FlashModel rebooted = flash.restarted();
  ParameterStore store(rebooted, kConfig);
  ParameterRegistry r;
  EXPECT_EQ(store.load(r), LoadResult::kDefaults);
  EXPECT_EQ(store.counters().copy_status[static_cast<std::size_t>(CopyStatus::kIncompatible)], 1U);
}

TEST(ParameterStore, EraseGivesDefaultsAfterTheRestart) {
  Stm32f4FlashModel flash;
  ASSERT_EQ(save_through(flash, values_with(5.0F, 20.0F, false)), SaveResult::kOk);
  ASSERT_EQ(save_through(flash, values_with(6.5F, 30.0F, true)), SaveResult::kOk);
  ParameterStore store(flash, kConfig);
  EXPECT_EQ(store.erase(), SaveResult::kOk);
  EXPECT_EQ(load_after_restart(flash), defaults());
}

TEST(Crc32, CheckValue) {
  fc::params::Crc32 crc;
  for (const char c : std::string_view("123456789")) crc.add(static_cast<std::uint8_t>(c));
  EXPECT_EQ(crc.value(), 0xCBF43926U);
}

}  // namespace
