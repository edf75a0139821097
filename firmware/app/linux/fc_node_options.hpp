// fc_node's command line: the options, their defaults and the one parser (every value
// checked; an unknown option, a missing value or a bad number is refused, exit status 2).
#pragma once

#include <cstdint>
#include <string>

#include "firmware/app/linux/state_link.hpp"
#include "firmware/app/linux/state_source_selector.hpp"
#include "hal/linux/command_line.hpp"

namespace fc::app::linux_node {

/// What fc_node flies.
enum class FlightProgram : std::uint8_t {
  kCommanded,        ///< the mode machine (FlightApplication), from FlightCommand frames on the bus
  kPaperExperiment,  ///< the paper's experiment: arms itself after 0.5 s of state, flies its helix from t = 0
};

inline const char* flight_program_name(FlightProgram p) {
  return p == FlightProgram::kCommanded ? "commanded" : "paper-experiment";
}

struct FcNodeOptions : fc::hal::linux_host::SilNodeOptions {
  bool use_double = false;
  bool use_fixed = false;      ///< --precision fixed: FlightController<fc::Q32> (node_scalar.hpp)
  /// FlightControllerConfig::flight() (what the STM32F405 image flies), or paper(). Without
  /// --config: flight() for --flight commanded, paper() for --flight paper-experiment (the
  /// paper's reproduction, ./tools/sim).
  bool flight_config = true;
  StateFormat state_format = StateFormat::kFd;
  std::uint32_t transfer_id_timeout_us = 16'000;
  FlightProgram program = FlightProgram::kCommanded;
  StateSource state_source = StateSource::kTruth;  ///< estimator: estimator_state_source.hpp
  double estimator_latency_ms = 5.0;               ///< the pose latency the estimator compensates
  /// --boot-faults: the board faults fc_node stands in for (Linux has none), commanded only:
  /// a fault record pending and a watchdog reset unacknowledged, each until acknowledge-faults.
  bool boot_fault_record = false;
  bool boot_watchdog_reset = false;
  /// --schedule position-deferred: a position tick in the STM32F405 image's order (the
  /// attitude loop first, the new setpoint from the next tick; flight_application.hpp).
  bool position_loop_deferred = false;
  std::string param_store;  ///< --param-store PATH: parameters from/to this file (fc_node_parameters.hpp); empty: none
};

void print_fc_node_usage();

/// False on any refused option (the caller prints the usage and exits 2).
bool parse_fc_node_options(int argc, char** argv, FcNodeOptions& o);

}  // namespace fc::app::linux_node
