#include "firmware/app/linux/fc_node_options.hpp"

#include <cstdio>
#include <string_view>

namespace fc::app::linux_node {

void print_fc_node_usage() {
  std::puts("usage: fc_node [--interface vcan0] [--mode lockstep|realtime] [--duration S]\n"
            "               [--precision float|double|fixed] [--state-format fd|classic]\n"
            "               [--transfer-id-timeout-ms MS] [--config paper|flight]\n"
            "               [--flight commanded|paper-experiment] [--out DIR]\n"
            "               [--state-source truth|estimator] [--estimator-latency-ms MS]\n"
            "               [--param-store PATH] [--boot-faults none|fault-record|watchdog-reset|both]\n"
            "               [--schedule position-first|position-deferred]\n"
            "  --flight commanded (default): the mode machine flies what FlightCommand frames from the\n"
            "      ground station (node 100) command; NodeStatus at 1 Hz carries the mode.\n"
            "  --flight paper-experiment: the paper's experiment (arms itself after 0.5 s of state and\n"
            "      flies the paper's helix from t = 0), what ./tools/sim flies.\n"
            "  --config: the controller's configuration; default flight (the STM32F405 image's) for\n"
            "      --flight commanded, paper for --flight paper-experiment.\n"
            "  --state-source truth (default): the plant's state over CAN; estimator: the onboard\n"
            "      estimate from RawIMU and MocapPose (docs/estimation.md), compensating\n"
            "      --estimator-latency-ms of pose latency (default 5).\n"
            "  --param-store PATH (commanded only): the node has the parameters of docs/parameters.md,\n"
            "      loaded from PATH at start (the defaults, the flight configuration, when there is none),\n"
            "      served over param.GetSet / param.ExecuteOpcode, saved to PATH; --config is then ignored.\n"
            "  --boot-faults (commanded only): stand in for a board whose earlier run left a fault record,\n"
            "      a watchdog reset, or both: every arm is refused for it until an acknowledge-faults\n"
            "      command is accepted (default none: Linux has neither).\n"
            "  --schedule position-deferred: a position tick in the STM32F405 image's order (the attitude\n"
            "      loop on the setpoint it has, then the position loop; its setpoint flies from the next\n"
            "      tick); default position-first (the position loop first, as in process by default).\n"
            "  --precision fixed: the controller in Q31.32 fixed point (docs/fixed-point.md); flies\n"
            "      --flight paper-experiment on --state-source truth only (the mode machine and the\n"
            "      estimator have no fixed-point build yet).");
}

bool parse_fc_node_options(int argc, char** argv, FcNodeOptions& o) {
  using fc::hal::linux_host::to_long;
  long ms = 0;
  bool config_given = false;
  bool boot_faults_given = false;
  const bool ok = fc::hal::linux_host::parse_sil_node_command_line(
      argc, argv, print_fc_node_usage, o, [&](std::string_view name, std::string_view v) {
        if (name == "--precision") {
          if (v != "float" && v != "double" && v != "fixed") return false;
          o.use_double = v == "double";
          o.use_fixed = v == "fixed";
        } else if (name == "--state-format") {
          if (v != "fd" && v != "classic") return false;
          o.state_format = v == "fd" ? StateFormat::kFd : StateFormat::kClassic;
        } else if (name == "--config") {
          if (v != "paper" && v != "flight") return false;
          o.flight_config = v == "flight";
          config_given = true;
        } else if (name == "--flight") {
          if (v != "commanded" && v != "paper-experiment") return false;
          o.program = v == "commanded" ? FlightProgram::kCommanded : FlightProgram::kPaperExperiment;
        } else if (name == "--state-source") {
          if (v != "truth" && v != "estimator") return false;
          o.state_source = v == "truth" ? StateSource::kTruth : StateSource::kEstimator;
        } else if (name == "--estimator-latency-ms") {
          if (!to_long(v, 0, 32, ms)) return false;
          o.estimator_latency_ms = static_cast<double>(ms);
        } else if (name == "--boot-faults") {
          if (v != "none" && v != "fault-record" && v != "watchdog-reset" && v != "both") return false;
          o.boot_fault_record = v == "fault-record" || v == "both";
          o.boot_watchdog_reset = v == "watchdog-reset" || v == "both";
          boot_faults_given = v != "none";
        } else if (name == "--schedule") {
          if (v != "position-first" && v != "position-deferred") return false;
          o.position_loop_deferred = v == "position-deferred";
        } else if (name == "--param-store") {
          if (v.empty()) return false;
          o.param_store = std::string(v);
        } else if (name == "--transfer-id-timeout-ms") {
          if (!to_long(v, 1, 3'600'000, ms)) return false;
          o.transfer_id_timeout_us = static_cast<std::uint32_t>(ms) * 1000U;
        } else {
          return false;
        }
        return true;
      });
  if (!config_given) o.flight_config = o.program == FlightProgram::kCommanded;
  if (ok && o.use_fixed && (o.program != FlightProgram::kPaperExperiment || o.state_source != StateSource::kTruth)) {
    (void)std::fprintf(stderr, "fc_node: --precision fixed flies --flight paper-experiment --state-source truth only\n");
    return false;
  }
  return ok && o.duration_s > 0.0 && (o.param_store.empty() || o.program == FlightProgram::kCommanded) &&
         (!boot_faults_given || o.program == FlightProgram::kCommanded);
}

}  // namespace fc::app::linux_node
