// FlightApplication's split schedule (the flight image's two interrupts) against tick() (fc_node's
// single thread): run in order on one thread, the two give the same rotor commands bit for bit,
// over a whole commanded flight (arm, takeoff, hover, a helix, land) and a state outage, in the
// paper's configuration and in flight() with its velocity mean over a noisy velocity; and the
// split side starts a flight exactly when the mode machine says so. Both orders of a position
// tick: the position loop first (tick(kPositionFirst)) and after the attitude loop, as the
// image's deferred interrupt runs it (tick(kPositionDeferred)); the two orders differ.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "firmware/app/flight_application.hpp"
#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::command;
using mode_test::healthy;
using mode_test::start;
using mode_test::takeoff_to;

template <typename T>
struct SplitRun {
  std::unique_ptr<FlightApplication<T>> single = std::make_unique<FlightApplication<T>>();
  std::unique_ptr<FlightApplication<T>> split = std::make_unique<FlightApplication<T>>();
  std::uint64_t flight_tick = 0;
  std::uint64_t now_us = 1'000'000;
  VehicleState<T> state{};
  bool state_alive = true;
  std::uint64_t state_time_us = 0;
  std::uint64_t divider = 5;
  std::uint64_t mismatches = 0;
  std::uint64_t closed_loop_ticks = 0;
  /// Measurement noise on the velocity both sides are given (a +-2 cm/s alternation and a
  /// 1 m/s glitch every 777 ms), so the period's mean differs from the tick's own sample and
  /// the gate leaves samples out of it.
  bool noisy_velocity = false;
  /// The split side hands the tick's own sample over, as the image did before it averaged
  /// (shows the comparison sees the mean).
  bool split_skips_mean = false;
  /// The image's order: the split side runs the position loop after the attitude loop, the
  /// single side is tick(kPositionDeferred) (or, with `single_position_first`, tick()).
  bool position_deferred = false;
  bool single_position_first = false;

  explicit SplitRun(const FlightControllerConfig<T>& config) {
    EXPECT_EQ(single->configure(config, FlightModeConfig<T>{}, {}), FlightApplication<T>::ConfigureResult::kOk);
    EXPECT_EQ(split->configure(config, FlightModeConfig<T>{}, {}), FlightApplication<T>::ConfigureResult::kOk);
    divider = static_cast<std::uint64_t>(config.position_divider);
  }

  FlightModeOutput<T> tick(const FlightCommand<T>& c = FlightCommand<T>{}) {
    now_us += 1000;
    if (state_alive) state_time_us = now_us;
    FlightModeInputs<T> in;
    in.now_us = now_us;
    in.has_state = true;
    in.state_time_us = state_time_us;
    in.state = state;
    if (noisy_velocity) {
      const std::uint64_t ms = now_us / 1000;
      in.state.velocity_m_s[0] += ms % 2 == 0 ? T(0.02) : T(-0.02);
      if (ms % 777 == 0) in.state.velocity_m_s[1] += T(1);
    }
    in.has_link = true;
    in.link_time_us = now_us;
    in.health = healthy();
    in.command = c;
    const auto a = single->tick(in, position_deferred && !single_position_first ? LoopSchedule::kPositionDeferred
                                                                                 : LoopSchedule::kPositionFirst);
    const CommandResult decided = split->decide_modes(in);
    const FlightModeOutput<T> mode = split->mode_output(in, decided);
    if (mode.start_flight) {
      split->start_flight();
      flight_tick = 0;
    }
    bool position_due = false;
    PositionInput<T> input;
    if (mode.drive == RotorDrive::kClosedLoop) {
      // The image's run_rotors(): prepare_position_input() on every closed-loop tick.
      position_due = flight_tick % divider == 0U;
      if (split_skips_mean) {
        input = {flight_tick, in.state, mode.reference};
      } else {
        split->prepare_position_input(flight_tick, in.state, mode, position_due ? &input : nullptr);
      }
      if (position_due && !position_deferred) split->position_tick(input.flight_tick, input.state, input.reference);
    }
    const RotorCommand<T> b = split->attitude_tick(flight_tick, in.state, mode);
    // The image's on_deferred_tick(), once the 1 kHz interrupt has returned.
    if (position_due && position_deferred) split->position_tick(input.flight_tick, input.state, input.reference);
    if (mode.drive == RotorDrive::kClosedLoop) {
      ++flight_tick;
      ++closed_loop_ticks;
    }
    EXPECT_EQ(a.mode.mode, mode.mode);
    for (std::size_t i = 0; i < 4; ++i) {
      if (!(a.command.rotor_speed_rad_s[i] == b.rotor_speed_rad_s[i])) ++mismatches;
    }
    // The vehicle follows the reference (plausible, smooth input for the controller).
    if (mode.drive == RotorDrive::kClosedLoop) {
      for (int i = 0; i < 3; ++i) {
        state.position_m[static_cast<std::size_t>(i)] = mode.reference.position_m[i];
        state.velocity_m_s[static_cast<std::size_t>(i)] = mode.reference.velocity_m_s[i];
      }
      state.euler_rad[2] = mode.reference.yaw_rad;
      if (state.position_m[2] > T(0)) {  // the ground holds it up (z down)
        state.position_m[2] = T(0);
        state.velocity_m_s[2] = T(0);
      }
    }
    return mode;
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
};

template <typename T>
void fly_and_compare(const FlightControllerConfig<T>& config, bool noisy_velocity = false, bool position_deferred = false) {
  SplitRun<T> r(config);
  r.noisy_velocity = noisy_velocity;
  r.position_deferred = position_deferred;
  r.run(100);
  ASSERT_EQ(r.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  ASSERT_EQ(r.tick(takeoff_to(T(1))).command_result, CommandResult::kAccepted);
  for (int i = 0; i < 20'000 && r.split->machine().mode() != FlightMode::kHover; ++i) r.tick();
  ASSERT_EQ(r.split->machine().mode(), FlightMode::kHover);
  r.run(500);
  ASSERT_EQ(r.tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kAccepted);
  r.run(3000);
  ASSERT_EQ(r.tick(command<T>(CommandKind::kLand)).command_result, CommandResult::kAccepted);
  for (int i = 0; i < 20'000 && r.split->machine().mode() != FlightMode::kDisarmed; ++i) r.tick();
  EXPECT_EQ(r.split->machine().mode(), FlightMode::kDisarmed);
  EXPECT_GT(r.closed_loop_ticks, 5000U);
  EXPECT_EQ(r.mismatches, 0U);
  EXPECT_EQ(r.split->flights_started(), 1U);
  EXPECT_EQ(r.single->flights_started(), 1U);
  // A state outage in hover: failsafe descent, recovery to a land, which starts a new flight.
  ASSERT_EQ(r.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  ASSERT_EQ(r.tick(takeoff_to(T(1))).command_result, CommandResult::kAccepted);
  for (int i = 0; i < 20'000 && r.split->machine().mode() != FlightMode::kHover; ++i) r.tick();
  r.state_alive = false;
  r.run(100);
  EXPECT_EQ(r.split->machine().mode(), FlightMode::kFailsafeDescent);
  r.state_alive = true;
  r.run(1000);
  EXPECT_EQ(r.split->machine().mode(), FlightMode::kLand);
  EXPECT_EQ(r.split->flights_started(), 3U);  // the second takeoff and the recovered land
  EXPECT_EQ(r.single->flights_started(), 3U);
  EXPECT_EQ(r.mismatches, 0U);
}

TEST(FlightApplicationSplit, SameCommandsAsTickBitForBitDouble) { fly_and_compare(FlightControllerConfig<double>::paper()); }

TEST(FlightApplicationSplit, SameCommandsAsTickBitForBitFloatPaperGainsFeasibleEnvelope) {
  // What the flight image flew before it flew flight(): the paper's gains, the feasible rates.
  FlightControllerConfig<float> c = FlightControllerConfig<float>::paper();
  c.position_law = PositionLawKind::kPpcNdicHdo;
  c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
  fly_and_compare(c);
}

TEST(FlightApplicationSplit, SameCommandsAsTickBitForBitFlightConfigurationWithTheVelocityMean) {
  // The flight image's configuration (firmware/app/stm32f405/flight_loops.cpp,
  // flight_image_configuration(): flight(), PPC+NDIC+HDO): the 1 kHz side builds the period's
  // velocity mean, gated by the position loop's published gate.
  FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
  ASSERT_TRUE(c.average_velocity_over_position_period);
  fly_and_compare(c, true);
}

TEST(FlightApplicationSplit, TheImagesOrderIsTickPositionDeferredBitForBit) {
  fly_and_compare(FlightControllerConfig<double>::paper(), false, true);
  FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
  c.position_law = PositionLawKind::kPpcNdicHdo;  // flight_image_configuration()
  fly_and_compare(c, true, true);
}

TEST(FlightApplicationSplit, TheTwoOrdersFlyDifferently) {
  // The image's order against tick(): the same until the closed loop starts, then each new
  // setpoint reaches the attitude loop one tick later, so the commands part.
  SplitRun<float> r(FlightControllerConfig<float>::flight());
  r.position_deferred = true;
  r.single_position_first = true;
  r.run(100);
  ASSERT_EQ(r.tick(command<float>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  EXPECT_EQ(r.mismatches, 0U);  // no closed loop yet
  ASSERT_EQ(r.tick(takeoff_to(1.0F)).command_result, CommandResult::kAccepted);
  r.run(2000);
  EXPECT_GT(r.mismatches, 1000U);
}

/// flight() on the noisy velocity: arm, take off, 5 s of flight.
void take_off_on_a_noisy_velocity(SplitRun<float>& r) {
  r.noisy_velocity = true;
  r.run(100);
  ASSERT_EQ(r.tick(command<float>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  ASSERT_EQ(r.tick(takeoff_to(1.0F)).command_result, CommandResult::kAccepted);
  r.run(5000);
}

TEST(FlightApplicationSplit, TheVelocityMeanReachesThePositionLoopAndTheGateLeavesGlitchesOut) {
  SplitRun<float> r(FlightControllerConfig<float>::flight());
  take_off_on_a_noisy_velocity(r);
  EXPECT_EQ(r.mismatches, 0U);
  // Each 1 m/s glitch is beyond the 0.3 m/s gate: the 6 glitches of the flight (ms 1554, 2331,
  // 3108, 3885, 4662, 5439) are all left out of the mean, on both sides alike; the one on a
  // position tick (ms 4662) is also refused by the position loop itself.
  for (const auto* app : {r.single.get(), r.split.get()}) {
    EXPECT_EQ(app->controller().status().velocity_samples_left_out_of_mean, 6U);
    EXPECT_EQ(app->controller().status().implausible_position_samples, 1U);
  }

  // Handing the tick's own sample over instead of the mean flies differently.
  SplitRun<float> raw(FlightControllerConfig<float>::flight());
  raw.split_skips_mean = true;
  take_off_on_a_noisy_velocity(raw);
  EXPECT_GT(raw.mismatches, 1000U);
  EXPECT_EQ(raw.split->controller().status().velocity_samples_left_out_of_mean, 0U);
}

TEST(FlightApplicationSplit, AttitudeSideGivesTheMachinesCommandOutsideTheClosedLoop) {
  auto app = std::make_unique<FlightApplication<float>>();
  ASSERT_EQ(app->configure(FlightControllerConfig<float>::paper(), FlightModeConfig<float>{}, {}),
            FlightApplication<float>::ConfigureResult::kOk);
  FlightModeOutput<float> idle;
  idle.drive = RotorDrive::kIdle;
  idle.rotor_command.rotor_speed_rad_s.fill(60.0F);
  const RotorCommand<float> c = app->attitude_tick(0, VehicleState<float>{}, idle);
  for (float w : c.rotor_speed_rad_s) EXPECT_EQ(w, 60.0F);
  FlightModeOutput<float> stopped;
  for (float w : app->attitude_tick(0, VehicleState<float>{}, stopped).rotor_speed_rad_s) EXPECT_EQ(w, 0.0F);
}

}  // namespace
}  // namespace fc::app
