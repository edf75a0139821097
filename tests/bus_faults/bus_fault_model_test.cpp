#include "sil/nodes/bus_fault_model.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

namespace {

using fc::protocol::CanAnyFrame;

CanAnyFrame fd_frame() {
  CanAnyFrame f;
  f.id = 0x1234567U;
  f.fd = true;
  f.length = 64;
  for (std::size_t i = 0; i < 64; ++i) f.data[i] = static_cast<std::uint8_t>(i * 7U + 3U);
  return f;
}

int bit_differences(const CanAnyFrame& a, const CanAnyFrame& b) {
  int n = 0;
  for (std::size_t i = 0; i < 64; ++i) n += std::popcount(static_cast<unsigned>(a.data[i] ^ b.data[i]));
  return n;
}

std::vector<int> fates(const sil::BusFaultRates& rates, std::uint64_t seed, int frames) {
  sil::BusFaultModel m(rates, seed);
  sil::BusFaultCounters c;
  std::vector<int> out;
  for (int i = 0; i < frames; ++i) {
    CanAnyFrame f = fd_frame();
    const sil::FrameDecision d = m.decide(f, c);
    out.push_back(static_cast<int>(d.fate) * 4 + (d.duplicate ? 2 : 0) + (d.reorder ? 1 : 0));
  }
  return out;
}

TEST(BusFaultModel, SameSeedSameFaultsOtherSeedOtherFaults) {
  sil::BusFaultRates r;
  r.drop = 0.1;
  r.duplicate = 0.1;
  r.reorder = 0.1;
  EXPECT_EQ(fates(r, 7, 5000), fates(r, 7, 5000));
  EXPECT_NE(fates(r, 7, 5000), fates(r, 8, 5000));
}

TEST(BusFaultModel, EnablingOneFaultDoesNotMoveAnother) {
  // The drops with duplicates enabled are exactly the drops without.
  sil::BusFaultRates a, b;
  a.drop = b.drop = 0.05;
  b.duplicate = 0.3;
  const std::vector<int> fa = fates(a, 3, 20000), fb = fates(b, 3, 20000);
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_EQ(fa[i] / 4, fb[i] / 4) << i;
}

TEST(BusFaultModel, LossRateWithinFourSigma) {
  sil::BusFaultRates r;
  r.drop = 0.01;
  sil::BusFaultModel m(r, 11);
  sil::BusFaultCounters c;
  constexpr int kFrames = 200000;
  for (int i = 0; i < kFrames; ++i) {
    CanAnyFrame f = fd_frame();
    (void)m.decide(f, c);
  }
  const double sigma = std::sqrt(kFrames * 0.01 * 0.99);
  EXPECT_NEAR(static_cast<double>(c.dropped), kFrames * 0.01, 4.0 * sigma);
}

TEST(BusFaultModel, BurstsAreExactlyTheirLength) {
  sil::BusFaultRates r;
  r.burst_start = 0.001;
  r.burst_length = 20;
  const std::vector<int> f = fates(r, 5, 200000);
  int run = 0, bursts = 0;
  for (int x : f) {
    if (x / 4 == static_cast<int>(sil::FrameFate::kBurstDrop)) {
      ++run;
    } else if (run > 0) {
      // Two bursts can start back to back (one draw right after the other ended): a
      // multiple of 20.
      EXPECT_EQ(run % 20, 0);
      bursts += run / 20;
      run = 0;
    }
  }
  EXPECT_GT(bursts, 100);
}

TEST(BusFaultModel, CorruptionFlipsExactlyOneBitWhereItSays) {
  sil::BusFaultRates payload, tail;
  payload.corrupt_payload = 1.0;
  tail.corrupt_tail = 1.0;
  sil::BusFaultModel mp(payload, 1), mt(tail, 1);
  sil::BusFaultCounters c;
  for (int i = 0; i < 1000; ++i) {
    const CanAnyFrame clean = fd_frame();
    CanAnyFrame p = clean, t = clean;
    (void)mp.decide(p, c);
    (void)mt.decide(t, c);
    EXPECT_EQ(bit_differences(clean, p), 1);
    EXPECT_EQ(p.data[63], clean.data[63]);  // the tail byte untouched
    EXPECT_EQ(bit_differences(clean, t), 1);
    EXPECT_NE(t.data[63], clean.data[63]);  // only the tail byte
  }
  EXPECT_EQ(c.corrupted_payload, 1000U);
  EXPECT_EQ(c.corrupted_tail, 1000U);
}

TEST(BusFaultModel, TruncationGoesToTheNextValidLength) {
  CanAnyFrame f = fd_frame();
  EXPECT_EQ(sil::truncated_length(f), 48);
  f.length = 12;
  EXPECT_EQ(sil::truncated_length(f), 8);
  f.length = 8;
  EXPECT_EQ(sil::truncated_length(f), 7);
  f.fd = false;
  f.length = 8;
  EXPECT_EQ(sil::truncated_length(f), 7);
  f.length = 0;
  EXPECT_EQ(sil::truncated_length(f), 0);
}

TEST(BusFaultModel, DelayStaysWithinDelayPlusJitter) {
  sil::BusFaultRates r;
  r.delay_us = 1000;
  r.jitter_us = 2000;
  sil::BusFaultModel m(r, 2);
  sil::BusFaultCounters c;
  std::uint32_t lo = ~0U, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    CanAnyFrame f = fd_frame();
    const sil::FrameDecision d = m.decide(f, c);
    lo = std::min(lo, d.delay_us);
    hi = std::max(hi, d.delay_us);
  }
  EXPECT_GE(lo, 1000U);
  EXPECT_LE(hi, 3000U);
  EXPECT_LT(lo, 1010U);  // the range is used, not a constant
  EXPECT_GT(hi, 2990U);
}

TEST(BusFaultWindows, SilenceAndBabbleAreHalfOpenIntervals) {
  sil::BusFaultWindows w;
  w.silence_start_us = 100;
  w.silence_length_us = 50;
  EXPECT_FALSE(w.silent_at(99));
  EXPECT_TRUE(w.silent_at(100));
  EXPECT_TRUE(w.silent_at(149));
  EXPECT_FALSE(w.silent_at(150));
  w.babble_start_us = 10;
  w.babble_length_us = 5;
  EXPECT_FALSE(w.babbling_at(12));  // no period: no babble
  w.babble_period_us = 100;
  EXPECT_TRUE(w.babbling_at(12));
  EXPECT_FALSE(w.babbling_at(15));
}

}  // namespace
