#include "sil/nodes/ground_station_script.hpp"

#include <sstream>
#include <utility>

#include "firmware/guidance/reference_kind.hpp"
#include "hal/linux/command_line.hpp"

namespace sil::ground {
namespace {

using fc::app::CommandKind;

bool number(const std::string& word, double& out) { return fc::hal::linux_host::to_double(word, out); }

template <typename Enum, std::size_t N, typename NameOf>
bool by_name(const std::string& word, Enum& out, NameOf name_of) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name_of(static_cast<Enum>(i)) == word) {
      out = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

bool parse_param(const std::vector<std::string>& args, Step& s) {
  s.kind = StepKind::kParam;
  if (args.empty()) return false;
  const std::string& op = args[0];
  const std::size_t n = args.size();
  if (op == "list") {
    s.param_op = ParamOp::kList;
    return n == 1;
  }
  if (op == "get") {
    s.param_op = ParamOp::kGet;
    if (n != 2) return false;
    s.param_name = args[1];
    return true;
  }
  if (op == "set") {
    s.param_op = ParamOp::kSet;
    if (n != 3 && n != 4) return false;
    s.param_name = args[1];
    s.param_value = args[2];
    if (n == 3) return true;
    static const std::pair<const char*, ParamType> kTypes[] = {
        {"integer", ParamType::kInteger}, {"real", ParamType::kReal}, {"boolean", ParamType::kBoolean},
        {"string", ParamType::kString}};
    for (const auto& [name, type] : kTypes) {
      if (args[3] == name) {
        s.param_type = type;
        return true;
      }
    }
    return false;
  }
  if (op == "save" || op == "erase") {
    s.param_op = ParamOp::kOpcode;
    s.param_number = op == "save" ? 0 : 1;
    return n == 1;
  }
  if (op == "opcode") {
    s.param_op = ParamOp::kOpcode;
    return n == 2 && fc::hal::linux_host::to_long(args[1], 0, 255, s.param_number);
  }
  if (op == "malformed") {
    if (n != 2) return false;
    static const std::pair<const char*, ParamOp> kKinds[] = {
        {"getset", ParamOp::kMalformedGetSet}, {"opcode", ParamOp::kMalformedOpcode}, {"crc", ParamOp::kMalformedCrc}};
    for (const auto& [name, kind] : kKinds) {
      if (args[1] == name) {
        s.param_op = kind;
        return true;
      }
    }
    return false;
  }
  if (op == "source") {
    s.param_op = ParamOp::kSource;
    return n == 2 && fc::hal::linux_host::to_long(args[1], 1, 127, s.param_number);
  }
  return false;
}

bool parse_step(const std::string& line, Step& s) {
  std::istringstream in(line);
  std::string verb;
  in >> verb;
  std::vector<std::string> args;
  for (std::string w; in >> w;) args.push_back(w);
  s.text = line;
  const auto simple = [&](CommandKind k) {
    s.kind = StepKind::kCommand;
    s.command.kind = k;
    return args.empty();
  };
  if (verb == "arm") return simple(CommandKind::kArm);
  if (verb == "disarm") return simple(CommandKind::kDisarm);
  if (verb == "kill") return simple(CommandKind::kKill);
  if (verb == "hold") return simple(CommandKind::kHold);
  if (verb == "land") return simple(CommandKind::kLand);
  if (verb == "acknowledge-faults") return simple(CommandKind::kAcknowledgeBootFaults);
  if (verb == "takeoff") {
    s.command.kind = CommandKind::kTakeoff;
    return args.size() == 1 && number(args[0], s.command.height_m);
  }
  if (verb == "goto") {
    s.command.kind = CommandKind::kGoTo;
    double p[3];
    if (args.size() != 3 || !number(args[0], p[0]) || !number(args[1], p[1]) || !number(args[2], p[2])) return false;
    s.command.position_m = fc::Vec3<double>(p[0], p[1], p[2]);
    return true;
  }
  if (verb == "start") {
    s.command.kind = CommandKind::kStartReference;
    return args.size() == 1 && fc::parse_reference_kind(args[0], s.command.reference);
  }
  if (verb == "expect") {
    s.kind = StepKind::kExpect;
    return args.size() == 1 && by_name<fc::app::CommandResult, fc::app::kCommandResultCount>(
                                   args[0], s.expected, fc::app::command_result_name);
  }
  if (verb == "wait-mode") {
    s.kind = StepKind::kWaitMode;
    s.seconds = 120.0;
    if (args.empty() || args.size() > 2) return false;
    if (args.size() == 2 && !(number(args[1], s.seconds) && s.seconds > 0)) return false;
    return by_name<fc::app::FlightMode, fc::app::kFlightModeCount>(args[0], s.mode, fc::app::flight_mode_name);
  }
  if (verb == "wait-node-s" || verb == "sleep") {
    s.kind = verb == "sleep" ? StepKind::kSleep : StepKind::kWaitNodeSeconds;
    return args.size() == 1 && number(args[0], s.seconds) && s.seconds >= 0;
  }
  if (verb == "heartbeat") {
    s.kind = StepKind::kHeartbeat;
    s.on = args.size() == 1 && args[0] == "on";
    return args.size() == 1 && (args[0] == "on" || args[0] == "off");
  }
  if (verb == "info") {
    s.kind = StepKind::kInfo;
    return args.empty();
  }
  if (verb == "param") return parse_param(args, s);
  if (verb == "restart") {
    s.kind = StepKind::kRestart;
    s.param_number = args.size() == 1 ? 1 : 0;  // 1: a wrong magic number
    return args.empty() || (args.size() == 1 && args[0] == "bad-magic");
  }
  if (verb == "expect-param") {
    s.kind = StepKind::kExpectParam;
    if (args.size() != 1) return false;
    s.param_value = args[0];
    static const char* const kResults[] = {"found", "unknown", "accepted", "refused", "ok", "no-answer"};
    for (const char* r : kResults) {
      if (args[0] == r) return true;
    }
    return false;
  }
  if (verb == "expect-value") {
    s.kind = StepKind::kExpectValue;
    return args.size() == 1 && number(args[0], s.seconds);  // the number, in `seconds`
  }
  if (verb == "shell") {
    s.kind = StepKind::kShell;
    const std::size_t at = line.find("shell") + 5;
    s.text = line.substr(at);
    return !args.empty();
  }
  return false;
}

}  // namespace

bool parse_script(const std::string& text, std::vector<Step>& steps, std::string& error) {
  std::istringstream lines(text);
  int number_of_line = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number_of_line;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    Step s;
    if (!parse_step(line, s)) {
      error = "step " + std::to_string(number_of_line) + ": \"" + line + "\"";
      return false;
    }
    steps.push_back(s);
  }
  return true;
}

}  // namespace sil::ground
