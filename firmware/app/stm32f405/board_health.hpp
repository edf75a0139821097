// The pre-arm health of the STM32F405 board (the mode machine's HealthInputs,
// firmware/app/flight_mode_machine.hpp) from what the boot found: platform-free, so a host
// test checks each rule (tests/unit/board_health_test.cpp).
//
//  - fault_record_unread: a recorded fault (hal/stm32f405/fault.hpp) that no acknowledge-faults
//    command has cleared since: it stays pending across later pin and software resets, so a
//    vehicle that faulted does not fly again unseen.
//  - crystal_running: the clock runs from the HSE through the PLL (no fallback to the HSI,
//    whose +-1 % at 25 C, RM0090 / DS8626, is beyond what CAN at 1 Mbit/s and the loop
//    timing are built for).
//  - watchdog_reset_unacknowledged: an IWDG or WWDG reset since the last acknowledge-faults
//    (counted across resets, hal/stm32f405/watchdog_reset_latch.hpp).
//  Both live in .noinit SRAM: a power cycle loses them and so counts as an acknowledge. Keeping
//  them through one needs the backup SRAM on VBAT or a flash word, which this board does not
//  assume.
//  - parameters_valid: the flight application configured.
//  - escs_reporting, esc_errors_steady: from the ESCs' esc.Status (esc_status_link.hpp).
#pragma once

#include "firmware/app/esc_health_monitor.hpp"
#include "firmware/app/flight_mode_machine.hpp"

namespace fc::app {

struct BoardHealthFacts {
  bool fault_record_pending = true;  ///< the defaults refuse, as HealthInputs'
  bool clock_from_crystal = false;
  bool watchdog_resets_unacknowledged = true;
  bool application_configured = false;
  bool boot_faults_acknowledged = false;  ///< an acknowledge-faults was accepted since this boot
};

constexpr HealthInputs board_health(const BoardHealthFacts& f, const EscHealth& esc) {
  HealthInputs h;
  h.fault_record_unread = f.fault_record_pending && !f.boot_faults_acknowledged;
  h.crystal_running = f.clock_from_crystal;
  h.watchdog_reset_unacknowledged = f.watchdog_resets_unacknowledged && !f.boot_faults_acknowledged;
  h.parameters_valid = f.application_configured;
  h.escs_reporting = esc.reporting;
  h.esc_errors_steady = esc.errors_steady;
  return h;
}

}  // namespace fc::app
