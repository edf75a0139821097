// The ground station's script: one step per line ('#' starts a comment), from a file or
// from the command line (there, steps separated by ';'). Parsed completely before anything is
// sent, so a typo fails the run before the vehicle arms.
//
//   arm | disarm | kill | hold | land           a FlightCommand of that kind
//   acknowledge-faults                          the same: the boot's fault record and watchdog
//                                               resets read (disarmed only)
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
//   restart [bad-magic]                         uavcan.protocol.RestartNode (with the magic number, or
//                                               a wrong one): ok | refused (ok false) | no-answer,
//                                               checked with expect-param; a node's uptime that
//                                               goes back (a restart) is reported and wait-node-s
//                                               counts on across it
// Parameters (uavcan.protocol.param.GetSet / ExecuteOpcode; results for expect-param):
//   param list                                  GetSet by index from 0 until the empty name
//                                               (found: at least one parameter)
//   param get NAME                              found | unknown
//   param set NAME VALUE [TYPE]                 accepted (the response holds VALUE) | refused
//                                               (it holds another value) | unknown (empty name);
//                                               TYPE integer|real|boolean|string, default: the
//                                               type the node reports for NAME (a get first;
//                                               an unknown NAME: unknown, no set sent); a real
//                                               may be nan, inf or -inf
//   param save | param erase | param opcode N   ExecuteOpcode 0, 1 or N: ok | refused (ok false)
//   param malformed getset|opcode|crc           a request that does not decode (union tag 7; 3
//                                               bytes; a wrong transfer CRC): expected no-answer
//   param source N                              the node ID the following requests come from
//                                               (default 100; another one is not served)
//   expect-param RESULT                         the last param step's result (or no-answer)
//   expect-value NUMBER                         the last GetSet response's value equals NUMBER
//                                               (as float32 for a real, exactly otherwise)
// A param request the node is expected to ignore (malformed, or from a source other than
// 100) waits 1 s for an answer and records no-answer; any other one fails the script after 5 s.
#pragma once

#include <string>
#include <vector>

#include "firmware/app/flight_mode.hpp"

namespace sil::ground {

enum class StepKind {
  kCommand, kExpect, kWaitMode, kWaitNodeSeconds, kSleep, kHeartbeat, kShell, kInfo, kParam, kExpectParam, kExpectValue,
  kRestart
};

enum class ParamOp { kList, kGet, kSet, kOpcode, kMalformedGetSet, kMalformedOpcode, kMalformedCrc, kSource };
/// A GetSet value's type; kAuto: the type the node reports.
enum class ParamType { kAuto, kInteger, kReal, kBoolean, kString };

struct Step {
  StepKind kind = StepKind::kCommand;
  fc::app::FlightCommand<double> command{};
  fc::app::CommandResult expected = fc::app::CommandResult::kAccepted;
  fc::app::FlightMode mode = fc::app::FlightMode::kDisarmed;
  double seconds = 0.0;
  bool on = true;
  std::string text;  ///< the line as written (for messages), or the shell command
  // param steps
  ParamOp param_op = ParamOp::kGet;
  std::string param_name, param_value;  ///< expect-param: param_value is the result expected
  ParamType param_type = ParamType::kAuto;
  long param_number = 0;  ///< the opcode, or the source node
};

/// Parses `text`, one step per line. On error: false, `error` names the step.
bool parse_script(const std::string& text, std::vector<Step>& steps, std::string& error);

}  // namespace sil::ground
