// What the flight image knows about itself, in one object a debugger (or a later
// telemetry message) can read: boot results and the counters of both loops. No logging
// on the real-time path: counting is the reporting. Each field has one writer (marked).
#pragma once

#include <cstdint>

#include "firmware/app/flight_application.hpp"
#include "firmware/app/flight_status_code.hpp"
#include "firmware/app/stm32f405/board_health.hpp"
#include "hal/stm32f405/bxcan.hpp"
#include "hal/stm32f405/clock.hpp"
#include "hal/stm32f405/fault.hpp"
#include "hal/stm32f405/reset_cause.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "hal/stm32f405/watchdog.hpp"

namespace fc::app {

struct BootStatus {  // written by image_main() before the loops start
  fc::hal::stm32f405::ResetCause reset_cause{};
  bool fault_record_pending = false;  ///< a recorded fault not acknowledged (this reset's or an earlier one's)
  fc::hal::stm32f405::FaultRecord fault_record{};
  std::uint32_t fault_resets = 0;  ///< recorded faults since power-up
  fc::hal::stm32f405::ClockReport clock{};
  FlightApplication<float>::ConfigureResult application = FlightApplication<float>::ConfigureResult::kOk;
  fc::hal::stm32f405::WatchdogResult watchdog = fc::hal::stm32f405::WatchdogResult::kOk;
  fc::hal::stm32f405::TickTimerResult tick_timer = fc::hal::stm32f405::TickTimerResult::kOk;
  fc::hal::stm32f405::CanStartResult can = fc::hal::stm32f405::CanStartResult::kOk;
};

struct AttitudeLoopStatus {  // written by the 1 kHz interrupt
  std::uint64_t ticks = 0;
  /// The mode, the last command judged and its answer, as NodeStatus carries them. The mode
  /// machine's own counters (per answer, per arm refusal, per automatic transition):
  /// flight_application().machine().counters().
  FlightStatusCode status{};
  std::uint32_t flight_start_deferrals = 0;  ///< a flight was to start while the previous one's position run was busy
  std::uint32_t attitude_hold_deferrals = 0;  ///< attitude-held ticks that waited for a position run to finish
  std::uint32_t attitude_runs = 0;           ///< closed-loop and attitude-held ticks
  std::uint32_t stop_commands = 0;           ///< ticks with every rotor commanded to 0 rad/s (disarmed, kill, end of descent)
  std::uint32_t open_loop_ticks = 0;         ///< ticks of the open-loop failsafe descent
  std::uint32_t node_status_due = 0;         ///< NodeStatus transfers the schedule asked for
  std::uint32_t position_overruns = 0;       ///< a position run was still busy when the next was due
  std::uint32_t watchdog_withheld = 0;       ///< ticks the kick was withheld (position loop stalled)
  std::uint32_t commands_not_sent = 0;
  /// An acknowledge-faults command was accepted: the fault record and the watchdog latch are
  /// cleared in RAM for the next boot, and this boot's pre-arm health no longer refuses on them.
  bool boot_faults_acknowledged = false;
};

struct PositionLoopStatus {  // written by the position interrupt
  std::uint32_t position_runs = 0;
  std::uint32_t empty_requests = 0;  ///< ran with no new snapshot (should stay 0)
};

struct FlightImageStatus {
  BootStatus boot{};
  AttitudeLoopStatus attitude{};
  PositionLoopStatus position{};
};

/// The image's status (a plain global with external linkage, so a debugger finds it as
/// `fc::app::g_flight_status`).
extern FlightImageStatus g_flight_status;

/// The pre-arm facts of a boot (board_health.hpp says what each refuses), and whether they were
/// acknowledged since: the application's configuration is judged by the loops.
inline BoardHealthFacts health_facts_of(const BootStatus& boot, bool boot_faults_acknowledged) {
  BoardHealthFacts f;
  f.fault_record_pending = boot.fault_record_pending;
  f.clock_from_crystal =
      boot.clock.source == fc::hal::stm32f405::ClockSource::kHsePll && boot.clock.failure == fc::hal::stm32f405::ClockFailure::kNone;
  f.watchdog_resets_unacknowledged = boot.reset_cause.watchdog_resets_unacknowledged != 0U;
  f.application_configured = boot.application == FlightApplication<float>::ConfigureResult::kOk;
  f.boot_faults_acknowledged = boot_faults_acknowledged;
  return f;
}

/// What an accepted acknowledge-faults does on the board: the records in .noinit RAM cleared
/// for the next boot, and the flag this boot's health reads. 1 kHz interrupt only.
inline void acknowledge_boot_faults_on_board(AttitudeLoopStatus& st) {
  fc::hal::stm32f405::acknowledge_fault_record();
  fc::hal::stm32f405::acknowledge_watchdog_resets();
  st.boot_faults_acknowledged = true;
}

}  // namespace fc::app
