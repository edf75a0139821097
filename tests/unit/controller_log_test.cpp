// The controller log's pieces: the SPSC ring (order, a full ring drops and counts, one
// producer thread and one consumer thread lose nothing they did not count), the record
// (every field is status()'s), and the CSV writer (a float reads back bit for bit).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "firmware/app/controller_log_record.hpp"
#include "firmware/app/linux/controller_log_writer.hpp"
#include "firmware/app/spsc_ring.hpp"

namespace {

TEST(SpscRing, PopsInPushOrderAndRefusesWhenFull) {
  fc::SpscRing<int, 4> ring;
  int v = 0;
  EXPECT_FALSE(ring.pop(v));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));  // full: refused, counted, nothing overwritten
  EXPECT_EQ(ring.dropped(), 1U);
  EXPECT_EQ(ring.size(), 4U);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
  // Wrap the slot index many times: order still holds.
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.push(i));
    ASSERT_TRUE(ring.pop(v));
    ASSERT_EQ(v, i);
  }
  EXPECT_EQ(ring.dropped(), 1U);
}

TEST(SpscRing, TwoThreadsReceiveEveryValueNotDroppedInOrder) {
  constexpr std::uint32_t kCount = 200'000;
  auto ring = std::make_unique<fc::SpscRing<std::uint32_t, 64>>();
  std::uint32_t pushed = 0;
  std::thread producer([&] {
    for (std::uint32_t i = 0; i < kCount; ++i) pushed += ring->push(i) ? 1U : 0U;
  });
  std::uint32_t received = 0, last = 0;
  bool ordered = true;
  std::uint32_t v = 0;
  // The consumer stops when the producer is done and the ring is empty.
  for (;;) {
    if (ring->pop(v)) {
      ordered = ordered && (received == 0 || v > last);
      last = v;
      ++received;
      continue;
    }
    if (received + ring->dropped() == kCount) break;
    std::this_thread::yield();
  }
  producer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received, pushed);
  EXPECT_EQ(received + ring->dropped(), kCount);
}

TEST(ControllerLogRecord, CarriesStatusCommandAndSampleTime) {
  fc::FlightControllerStatus<float> s;
  s.envelope_m = {1.f, 2.f, 3.f};
  s.disturbance_force_estimate_N = {0.5f, -0.25f, 4.f};
  s.requested_accel_m_s2 = {7.f, 8.f, 9.f};
  s.achieved_accel_m_s2 = {6.f, 5.f, 4.f};
  s.lift_N = 12.5f;
  s.attitude_reference_rad = {0.1f, 0.2f, 0.3f};
  s.attitude_command_rad = {0.11f, 0.21f, 0.31f};
  s.attitude_disturbance_estimate_rad_s2 = {-1.f, -2.f, -3.f};
  s.tilt_limited_count = 11;
  s.thrust_limited_count = 12;
  s.envelope_clamp_count = 13;
  s.rejected_position_samples = 14;
  s.position_component_rejections = 15;
  s.mixer_saturation_count = 16;
  s.pitch_floor_count = 17;
  s.rejected_attitude_samples = 18;
  s.attitude_component_rejections = 19;
  fc::RotorCommand<float> c;
  c.rotor_speed_rad_s = {100.f, 200.f, 300.f, 400.f};
  const auto r = fc::make_controller_log_record(s, 123'456'789ULL, 42U, c);
  EXPECT_EQ(r.sample_time_us, 123'456'789ULL);
  EXPECT_EQ(r.flight_tick, 42U);
  for (int i = 0; i < 3; ++i) {
    const auto j = static_cast<std::size_t>(i);
    EXPECT_EQ(r.envelope_m[j], s.envelope_m[i]);
    EXPECT_EQ(r.disturbance_force_estimate_N[j], s.disturbance_force_estimate_N[i]);
    EXPECT_EQ(r.requested_accel_m_s2[j], s.requested_accel_m_s2[i]);
    EXPECT_EQ(r.achieved_accel_m_s2[j], s.achieved_accel_m_s2[i]);
    EXPECT_EQ(r.attitude_reference_rad[j], s.attitude_reference_rad[i]);
    EXPECT_EQ(r.attitude_command_rad[j], s.attitude_command_rad[i]);
    EXPECT_EQ(r.attitude_disturbance_estimate_rad_s2[j], s.attitude_disturbance_estimate_rad_s2[i]);
  }
  EXPECT_EQ(r.lift_N, 12.5f);
  EXPECT_EQ(r.rotor_command_rad_s, c.rotor_speed_rad_s);
  EXPECT_EQ(r.tilt_limited_count, 11U);
  EXPECT_EQ(r.thrust_limited_count, 12U);
  EXPECT_EQ(r.envelope_clamp_count, 13U);
  EXPECT_EQ(r.rejected_position_samples, 14U);
  EXPECT_EQ(r.position_component_rejections, 15U);
  EXPECT_EQ(r.mixer_saturation_count, 16U);
  EXPECT_EQ(r.pitch_floor_count, 17U);
  EXPECT_EQ(r.rejected_attitude_samples, 18U);
  EXPECT_EQ(r.attitude_component_rejections, 19U);
}

int count_fields(const std::string& line) {
  int n = 1;
  for (char ch : line) n += ch == ',' ? 1 : 0;
  return n;
}

TEST(ControllerLogWriter, FloatsReadBackBitForBitAndRowMatchesHeader) {
  const std::string path = ::testing::TempDir() + "controller_log_test.csv";
  fc::ControllerLogRecord<float> r;
  r.sample_time_us = 500'000;
  r.flight_tick = 5;
  r.disturbance_force_estimate_N = {0.1f, 1.0f / 3.0f, -3.14159274f};
  r.lift_N = 1e-7f;
  {
    fc::app::linux_node::ControllerLogWriter w;
    ASSERT_TRUE(w.open(path));
    w.write(r);
    EXPECT_EQ(w.records_written(), 1U);
    EXPECT_EQ(w.write_errors(), 0U);
  }
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char header[2048], row[2048];
  ASSERT_NE(std::fgets(header, sizeof header, f), nullptr);
  ASSERT_NE(std::fgets(row, sizeof row, f), nullptr);
  std::fclose(f);
  EXPECT_EQ(std::string(header), fc::app::linux_node::ControllerLogWriter::kHeader);
  EXPECT_EQ(count_fields(header), count_fields(row));
  unsigned long long t = 0;
  unsigned tick = 0;
  double ts = 0, rho[3], fd[3];
  ASSERT_EQ(std::sscanf(row, "%llu,%u,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &tick, &ts, &rho[0], &rho[1], &rho[2], &fd[0],
                        &fd[1], &fd[2]),
            9);
  EXPECT_EQ(t, 500'000ULL);
  EXPECT_EQ(tick, 5U);
  EXPECT_DOUBLE_EQ(ts, 0.005);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(static_cast<float>(fd[i]), r.disturbance_force_estimate_N[i]);
  std::remove(path.c_str());
}

TEST(ControllerLogWriter, UnwritablePathIsReportedNotFatal) {
  fc::app::linux_node::ControllerLogWriter w;
  EXPECT_FALSE(w.open("/nonexistent-dir/controller_log.csv"));
  EXPECT_FALSE(w.is_open());
  w.write(fc::ControllerLogRecord<float>{});  // ignored, no crash
  EXPECT_EQ(w.records_written(), 0U);
}

TEST(ControllerLogWriter, DrainMovesEveryRecordFromTheRing) {
  const std::string path = ::testing::TempDir() + "controller_log_drain.csv";
  auto ring = std::make_unique<fc::SpscRing<fc::ControllerLogRecord<double>, 8>>();
  for (std::uint32_t i = 0; i < 5; ++i) {
    fc::ControllerLogRecord<double> r;
    r.flight_tick = 5 * i;
    ASSERT_TRUE(ring->push(r));
  }
  fc::app::linux_node::ControllerLogWriter w;
  ASSERT_TRUE(w.open(path));
  fc::ControllerLogRecord<double> scratch;
  EXPECT_EQ(fc::app::linux_node::drain_controller_log(*ring, w, scratch), 5U);
  EXPECT_EQ(ring->size(), 0U);
  EXPECT_EQ(w.records_written(), 5U);
  w.close();
  std::remove(path.c_str());
}

}  // namespace
