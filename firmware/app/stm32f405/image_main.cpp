// The flight image's entry (called by Reset_Handler, hal/stm32f405/startup.cpp): boot
// diagnostics, clocks, the flight application, the watchdog, the 1 kHz tick, CAN; then sleep.
//
// Order matters: the fault record and reset cause are taken first (before anything can
// fault again); the application and the link's receivers exist before the tick that uses
// them; the watchdog starts right before the tick that kicks it; CAN comes last because
// its waits are the longest (bounded, and by then the tick keeps the watchdog fed).
#include "firmware/app/stm32f405/flight_loops.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/idle.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "hal/stm32f405/clock.hpp"
#include "hal/stm32f405/fault.hpp"
#include "hal/stm32f405/reset_cause.hpp"
#include "hal/stm32f405/startup.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "hal/stm32f405/watchdog.hpp"

[[noreturn]] void fc::hal::image_main() {
  namespace hal = fc::hal::stm32f405;
  fc::app::BootStatus& boot = fc::app::g_flight_status.boot;

  boot.reset_cause = hal::take_reset_cause();
  boot.fault_record_pending = hal::read_fault_record(boot.fault_record);
  boot.fault_resets = hal::fault_reset_count();
  hal::enable_fault_exceptions();

  boot.clock = hal::configure_clock();
  boot.application = fc::app::prepare_flight_loops();
  fc::app::prepare_vehicle_link();

  boot.watchdog = hal::start_watchdog();
  boot.tick_timer = hal::tick_timer().start(boot.clock.tree.apb1_timer_hz);
  boot.can = fc::app::start_vehicle_link(boot.clock.tree.pclk1_hz);

  for (;;) fc::app::idle();
}
