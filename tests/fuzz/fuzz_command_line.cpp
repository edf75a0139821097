// The programs' command-line readers: hal/linux/command_line.hpp (CommandLine::parse,
// take_sil_node_option, to_double, to_long) and sil/experiment/scenario_options.hpp
// (apply_scenario_option), as fc_node, plant_node and helix_experiment chain them.
//
// Input: NUL-separated tokens, the argv after the program name.
// Invariants:
//   - to_double / to_long: success only for a whole finite number (in range), equal to
//     what strtod / strtol read; failure leaves the output untouched;
//   - CommandLine::parse hands on_option every token but -h/--help exactly once, in
//     order, each non-flag name with the token after it as its value; it returns true
//     only when every option was taken;
//   - a refused option (unknown name or bad value) leaves the options untouched (node
//     options compared field by field, the scenario by its JSON and its command line);
//   - a taken option leaves every value in its documented range and the scenario's JSON
//     without NaN or infinity;
//   - reproduction: the scenario's command line (scenario_command_line), read back into a
//     default spec, gives the same scenario JSON (what the campaign relies on).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "hal/linux/command_line.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {
using fc::hal::linux_host::OptionUse;
using fc::hal::linux_host::SilNodeOptions;

std::string scenario_json(const sil::FlightSpec& spec) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  FUZZ_CHECK(f != nullptr);
  sil::write_scenario_json(f, spec);
  std::fclose(f);
  std::string s(buf, len);
  std::free(buf);
  return s;
}

std::vector<std::string> split_tokens(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t at = s.find(sep, start);
    const std::size_t end = at == std::string::npos ? s.size() : at;
    out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

void check_numbers(const std::string& token) {
  double d = 12345.0;
  errno = 0;
  char* end = nullptr;
  const double expected = std::strtod(token.c_str(), &end);
  const bool whole = !token.empty() && end == token.c_str() + token.size() && errno == 0 && std::isfinite(expected);
  if (fc::hal::linux_host::to_double(token, d)) {
    FUZZ_CHECK(whole && std::isfinite(d) && (d == expected || (std::isnan(d) && std::isnan(expected))));
  } else {
    FUZZ_CHECK(d == 12345.0);
  }
  long n = -7;
  if (fc::hal::linux_host::to_long(token, -1000, 1000000, n)) {
    FUZZ_CHECK(n >= -1000 && n <= 1000000 && n == std::strtol(token.c_str(), nullptr, 10));
  } else {
    FUZZ_CHECK(n == -7);
  }
}

bool same_node_options(const SilNodeOptions& a, const SilNodeOptions& b) {
  return a.interface_name == b.interface_name && a.lockstep == b.lockstep && a.duration_s == b.duration_s &&
         a.out_dir == b.out_dir;
}

void check_scenario_ranges(const sil::FlightSpec& spec) {
  const sil::VehicleScenario& s = spec.scenario;
  FUZZ_CHECK(s.scales.mass > 0.0 && std::isfinite(s.scales.mass));
  for (double k : s.scales.inertia) FUZZ_CHECK(k > 0.0 && std::isfinite(k));
  FUZZ_CHECK(s.scales.lift_coeff > 0.0 && s.scales.yaw_coeff > 0.0 && s.scales.drag >= 0.0);
  FUZZ_CHECK(s.lift_decay_per_s >= 0.0 && s.lift_decay_per_s < 0.1);
  FUZZ_CHECK(s.sensors.latency_s >= 0.0 && s.sensors.latency_s < 0.063);
  FUZZ_CHECK(s.sensors.sample_period_s >= 1e-3 && s.sensors.sample_period_s <= 1.0);
  FUZZ_CHECK(s.rotor_time_constant_s >= 0.0 && s.rotor_time_constant_s <= 1.0);
  FUZZ_CHECK(s.rotor_accel_limit_rad_s2 >= 0.0);
  const std::string json = scenario_json(spec);
  FUZZ_CHECK(json.find("nan") == std::string::npos && json.find("inf") == std::string::npos);
}

/// The scenario's own command line, read back into a default spec.
void check_reproduction(const sil::FlightSpec& spec) {
  const std::vector<std::string> tokens = split_tokens(sil::scenario_command_line(spec), ' ');
  FUZZ_CHECK(tokens.size() % 2 == 0);
  sil::FlightSpec again;
  for (std::size_t i = 0; i + 1 < tokens.size(); i += 2) {
    FUZZ_CHECK(sil::apply_scenario_option(tokens[i], tokens[i + 1], again) == sil::OptionResult::kTaken);
  }
  FUZZ_CHECK(scenario_json(again) == scenario_json(spec));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> tokens = split_tokens(std::string(reinterpret_cast<const char*>(data), size), '\0');
  if (tokens.size() > 64) tokens.resize(64);
  for (const std::string& t : tokens) check_numbers(t);

  std::vector<char*> argv;
  std::string program = "fuzz_command_line";
  argv.push_back(program.data());
  for (std::string& t : tokens) argv.push_back(t.data());
  const int argc = static_cast<int>(argv.size());

  SilNodeOptions node;
  sil::FlightSpec spec;
  const std::initializer_list<std::string_view> flags = {"--through-can", "--classic-state"};
  int next_index = 1;  // the argv index the next call must come from
  bool all_taken = true;
  const fc::hal::linux_host::CommandLine command_line(argc, argv.data());
  const bool parsed = command_line.parse(flags, [&](std::string_view name, std::string_view value) {
    while (next_index < argc && (std::string_view(argv[static_cast<std::size_t>(next_index)]) == "-h" ||
                                 std::string_view(argv[static_cast<std::size_t>(next_index)]) == "--help")) {
      ++next_index;
    }
    FUZZ_CHECK(next_index < argc && name.data() == argv[static_cast<std::size_t>(next_index)]);
    bool flag = false;
    for (std::string_view f : flags) flag = flag || f == name;
    if (flag) {
      FUZZ_CHECK(value.empty());
      next_index += 1;
      return true;
    }
    FUZZ_CHECK(next_index + 1 < argc && value.data() == argv[static_cast<std::size_t>(next_index + 1)]);
    next_index += 2;

    const SilNodeOptions node_before = node;
    const OptionUse use = fc::hal::linux_host::take_sil_node_option(name, value, node);
    if (use != OptionUse::kTaken) FUZZ_CHECK(same_node_options(node, node_before));
    if (use == OptionUse::kTaken) {
      FUZZ_CHECK(node.duration_s > 0.0 && node.duration_s <= 86400.0);
      return true;
    }
    if (use == OptionUse::kBadValue) {
      all_taken = false;
      return false;
    }
    const std::string json_before = scenario_json(spec);
    const std::string line_before = sil::scenario_command_line(spec);
    const sil::OptionResult r = sil::apply_scenario_option(name, value, spec);
    if (r != sil::OptionResult::kTaken) {
      FUZZ_CHECK(scenario_json(spec) == json_before && sil::scenario_command_line(spec) == line_before);
      all_taken = false;
      return false;
    }
    check_scenario_ranges(spec);
    check_reproduction(spec);
    return true;
  });
  if (parsed) {
    FUZZ_CHECK(all_taken);
    while (next_index < argc && (std::string_view(argv[static_cast<std::size_t>(next_index)]) == "-h" ||
                                 std::string_view(argv[static_cast<std::size_t>(next_index)]) == "--help")) {
      ++next_index;
    }
    FUZZ_CHECK(next_index == argc);
  }
  return 0;
}
