// fc_node's lockstep tick clock (lockstep_sample_clock.hpp) and the reaction it gives a
// restarted sender (a plant killed and started again, its sample clock from 0): the samples
// of one source keep their own times; a sample time behind the last tick is a new source,
// counted, placed one period after the last tick (the clock stays monotonic), and on that
// tick the old source's state is lost, so each program applies its state-loss rule:
// paper-experiment fails safe (0 rad/s) and re-arms only after 1 s of valid, level state
// (a new flight); the commanded program leaves a flying mode for the failsafe descent.
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/app/flight_command_from_bus.hpp"
#include "firmware/app/flight_status_code.hpp"
#include "firmware/app/linux/commanded_program.hpp"
#include "firmware/app/linux/lockstep_sample_clock.hpp"
#include "firmware/app/linux/paper_experiment_program.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/flight_command.hpp"

namespace fc::app::linux_node {
namespace {

constexpr std::uint64_t kMs = 1000;

TEST(LockstepSampleClock, OneSourceKeepsItsSampleTimes) {
  LockstepSampleClock clock;
  for (std::uint64_t t : {0ULL, 1000ULL, 2000ULL, 2000ULL, 9000ULL}) {  // a repeat, a gap
    const LockstepSampleClock::Placed p = clock.place(t);
    EXPECT_EQ(p.tick_us, t);
    EXPECT_FALSE(p.new_source);
    clock.ticked(p.tick_us);
  }
  EXPECT_EQ(clock.new_sources(), 0U);
  EXPECT_EQ(clock.offset_us(), 0U);
}

TEST(LockstepSampleClock, ASampleTimeBehindTheLastTickIsANewSourceOnePeriodLater) {
  LockstepSampleClock clock;
  clock.ticked(clock.place(7'830 * kMs).tick_us);
  LockstepSampleClock::Placed p = clock.place(0);  // the restarted plant's first sample
  EXPECT_TRUE(p.new_source);
  EXPECT_EQ(p.tick_us, 7'831 * kMs);
  EXPECT_EQ(clock.new_sources(), 1U);
  clock.ticked(p.tick_us);
  p = clock.place(1 * kMs);  // its next samples follow at its own pace, offset
  EXPECT_FALSE(p.new_source);
  EXPECT_EQ(p.tick_us, 7'832 * kMs);
  clock.ticked(p.tick_us);
  EXPECT_EQ(clock.place(1 * kMs).tick_us, 7'832 * kMs);  // its resend: the same tick
  EXPECT_EQ(clock.place(5 * kMs).tick_us, 7'836 * kMs);  // a gap of its own: kept
  clock.ticked(7'836 * kMs);
  p = clock.place(2 * kMs);  // restarted again
  EXPECT_TRUE(p.new_source);
  EXPECT_EQ(p.tick_us, 7'837 * kMs);
  EXPECT_EQ(clock.new_sources(), 2U);
}

/// fc_node's lockstep loop in small: each sample placed on the clock; on a new source's tick
/// the programs see no state (the old source's state is lost), from its next sample the new one.
struct Link {
  LockstepSampleClock clock;
  bool source_state_lost = false;
  template <typename Tick>
  void sample(std::uint64_t sample_us, Tick&& tick) {
    const LockstepSampleClock::Placed p = clock.place(sample_us);
    if (p.new_source) source_state_lost = true;
    StateInput<float> in;
    in.has_state = !source_state_lost;
    in.time_us = p.tick_us;
    tick(p.tick_us, in);
    clock.ticked(p.tick_us);
    source_state_lost = false;  // the sample of this tick was valid: the next tick flies on it
  }
};

bool stopped(const RotorCommand<float>& c) {
  for (float w : c.rotor_speed_rad_s) {
    if (w != 0.0F) return false;
  }
  return true;
}

TEST(LockstepSampleClock, PaperExperimentFailsSafeOnANewSourceAndStartsANewFlightAfterOneSecondLevel) {
  PaperExperimentProgram<float, 16> program;
  PaperExperimentProgram<float, 16>::LogRing log;
  FlightControllerConfig<float> config = FlightControllerConfig<float>::paper();
  ASSERT_TRUE(program.configure(config));
  Link link;
  RotorCommand<float> last{};
  const auto tick = [&](std::uint64_t now_us, const StateInput<float>& in) {
    last = program.tick(now_us, in, log, [](VehicleState<float>&) {});
  };
  // The first plant: armed after 0.5 s of valid, level state, then 1.5 s of flight.
  for (std::uint64_t t = 0; t <= 2'000 * kMs; t += kMs) link.sample(t, tick);
  ASSERT_FALSE(stopped(last));
  const std::uint64_t first_flight_ticks = program.flight_ticks();
  EXPECT_GT(first_flight_ticks, 1'400U);
  // The plant restarted: its sample clock from 0. The tick of its first sample fails safe.
  link.sample(0, tick);
  EXPECT_EQ(link.clock.new_sources(), 1U);
  EXPECT_TRUE(stopped(last));
  // Failsafe -> armed only after 1 s of valid, level state (the new source's), then a new
  // flight from t = 0.
  std::uint64_t t = kMs;
  for (; t < 1'000 * kMs; t += kMs) {
    link.sample(t, tick);
    ASSERT_TRUE(stopped(last)) << "re-armed " << t << " us into the new source";
  }
  for (; t <= 1'100 * kMs; t += kMs) link.sample(t, tick);
  EXPECT_FALSE(stopped(last));
  EXPECT_LT(program.flight_ticks(), 120U);  // a new flight, not the first one's clock
}

using Commanded = CommandedProgram<float, 16, 16>;

struct CommandedRig {
  Commanded program{};
  Commanded::LogRing log{};
  Commanded::ModeLogRing mode_log{};
  Link link;
  std::uint64_t sample_us = 0;  // the current plant's sample clock
  std::uint8_t command_tid = 0, esc_tid = 0;

  CommandedRig() {
    FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
    c.position_law = PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
    EXPECT_TRUE(program.configure(c));
  }
  void esc_statuses(std::uint64_t now_us) {
    for (std::uint8_t i = 0; i < 4; ++i) {
      protocol::EscStatusMessage m;
      m.esc_index = i;
      m.voltage_v = 14.8F;
      m.temperature_k = 298.15F;
      protocol::EscStatusFrames f{};
      ASSERT_EQ(protocol::encode_esc_status(m, esc_tid, protocol::kPlantNodeId, f), 3U);
      esc_tid = protocol::next_transfer_id(esc_tid);
      for (const auto& frame : f) ASSERT_TRUE(program.offer_esc_status(frame, now_us, now_us));
    }
  }
  /// `ms` samples of the current plant (a level vehicle at rest on the ground).
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      link.sample(sample_us, [this](std::uint64_t now_us, const StateInput<float>& in) {
        if (now_us % (25 * kMs) == 0) esc_statuses(now_us);
        program.tick(now_us, in, log, mode_log);
      });
      sample_us += kMs;
    }
  }
  void command(const FlightCommand<double>& c) {
    const protocol::CanFrame f = protocol::encode_flight_command(
        to_flight_command_message(c, protocol::kFlightControllerNodeId), command_tid, protocol::kGroundStationNodeId);
    command_tid = protocol::next_transfer_id(command_tid);
    EXPECT_TRUE(program.offer_frame(f, link.clock.last_tick_us()));
    run_ms(1);
  }
};

TEST(LockstepSampleClock, CommandedProgramLeavesAFlyingModeForTheFailsafeDescentOnANewSource) {
  CommandedRig r;
  r.run_ms(300);
  FlightCommand<double> c;
  c.kind = CommandKind::kArm;
  r.command(c);
  ASSERT_EQ(r.program.mode(), FlightMode::kArmed);
  c.kind = CommandKind::kTakeoff;
  c.height_m = 1.5;
  r.command(c);
  r.run_ms(200);
  ASSERT_EQ(r.program.mode(), FlightMode::kTakeoff);
  r.sample_us = 0;  // the plant restarted
  r.run_ms(1);
  EXPECT_EQ(r.link.clock.new_sources(), 1U);
  EXPECT_EQ(r.program.mode(), FlightMode::kFailsafeDescent);
}

}  // namespace
}  // namespace fc::app::linux_node
