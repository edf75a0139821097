// The ground station's script: one step per line ('#' starts a comment), from a file or
// from the command line (there, steps separated by ';'). Parsed completely before anything is
// sent, so a typo fails the run before the vehicle arms.
//
//   arm | disarm | kill | hold | land           a FlightCommand of that kind
//   takeoff H                                   climb H m above the arming point
//   goto X Y Z                                  fly to (X, Y, Z) m (inertial, z down)
//   start REFERENCE                             helix | lemniscate | hover | waypoints | paper-helix
//   expect RESULT                               the last command's answer must be RESULT
//                                               (accepted, state-stale, wrong-mode, ...)
//   wait-mode MODE [TIMEOUT_S]                  until the node reports MODE (default 120 s wall)
//   wait-node-s S                               until the node's uptime has moved on S seconds
//   sleep S                                     S seconds of wall time
//   heartbeat on|off                            keep the link alive (default on, 20 Hz)
//   shell COMMAND...                            run COMMAND with /bin/sh (e.g. a fault injection)
//   info                                        uavcan.protocol.GetNodeInfo: name, version, commit, ID
#pragma once

#include <string>
#include <vector>

#include "firmware/app/flight_mode.hpp"

namespace sil::ground {

enum class StepKind { kCommand, kExpect, kWaitMode, kWaitNodeSeconds, kSleep, kHeartbeat, kShell, kInfo };

struct Step {
  StepKind kind = StepKind::kCommand;
  fc::app::FlightCommand<double> command{};
  fc::app::CommandResult expected = fc::app::CommandResult::kAccepted;
  fc::app::FlightMode mode = fc::app::FlightMode::kDisarmed;
  double seconds = 0.0;
  bool on = true;
  std::string text;  ///< the line as written (for messages), or the shell command
};

/// Parses `text`, one step per line. On error: false, `error` names the step.
bool parse_script(const std::string& text, std::vector<Step>& steps, std::string& error);

}  // namespace sil::ground
