// The `--name value` command lines of the SIL's host processes (fc_node, plant_node,
// helix_experiment, can_inject, can_record), and the options both nodes share: one reader, so that a missing value, an
// unknown option and a number that is not one are refused the same way everywhere (a
// mistyped `--duration 3O` must not fly a 0 s flight).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>

namespace fc::hal::linux_host {

/// The whole of `text` as a finite double.
inline bool to_double(std::string_view text, double& out) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno != 0 || !std::isfinite(v)) return false;
  out = v;
  return true;
}

/// The whole of `text` as a decimal integer in [min, max].
inline bool to_long(std::string_view text, long min, long max, long& out) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno != 0 || v < min || v > max) return false;
  out = v;
  return true;
}

/// The options both SIL nodes (fc_node, plant_node) take.
struct SilNodeOptions {
  std::string interface_name = "vcan0";  ///< --interface
  bool lockstep = true;                  ///< --mode lockstep|realtime
  double duration_s = 30.0;              ///< --duration S (> 0)
  std::string out_dir = "out/sil";       ///< --out DIR
};

enum class OptionUse : unsigned char { kTaken, kNotMine, kBadValue };

/// Takes `name value` when it is one of SilNodeOptions. kNotMine and kBadValue leave `o` untouched.
inline OptionUse take_sil_node_option(std::string_view name, std::string_view value, SilNodeOptions& o) {
  if (name == "--interface") {
    o.interface_name = value;
  } else if (name == "--mode") {
    if (value != "lockstep" && value != "realtime") return OptionUse::kBadValue;
    o.lockstep = value == "lockstep";
  } else if (name == "--duration") {
    // Bounded: a day of flight; 5e77 s would overflow the tick count (and size buffers).
    // Read into a local: a refused value must not stay behind in the options.
    double duration_s = 0.0;
    if (!to_double(value, duration_s) || duration_s <= 0.0 || duration_s > 86400.0) return OptionUse::kBadValue;
    o.duration_s = duration_s;
  } else if (name == "--out") {
    o.out_dir = value;
  } else {
    return OptionUse::kNotMine;
  }
  return OptionUse::kTaken;
}

class CommandLine {
 public:
  CommandLine(int argc, char** argv) : argc_(argc), argv_(argv) {}

  /// -h or --help anywhere.
  bool wants_help() const {
    for (int i = 1; i < argc_; ++i) {
      const std::string_view a = argv_[i];
      if (a == "-h" || a == "--help") return true;
    }
    return false;
  }

  /// With -h or --help: prints the usage and ends the process with status 0.
  void exit_on_help(void (*usage)()) const {
    if (!wants_help()) return;
    usage();
    std::exit(0);
  }

  /// Calls on_option(name, value) for every option in order; `flags` take no value (their
  /// value is empty). Returns false, with a message on stderr, at the first option that
  /// lacks its value or that on_option refuses (unknown name or bad value).
  template <typename OnOption>
  bool parse(std::initializer_list<std::string_view> flags, OnOption&& on_option) const {
    const char* program = argc_ > 0 ? argv_[0] : "";
    for (int i = 1; i < argc_; ++i) {
      const std::string_view name = argv_[i];
      if (name == "-h" || name == "--help") continue;
      bool flag = false;
      for (std::string_view f : flags) flag = flag || f == name;
      if (!flag && i + 1 >= argc_) {
        // (void): a message stderr cannot take has nowhere else to go; the false return says it.
        (void)std::fprintf(stderr, "%s: %s needs a value\n", program, argv_[i]);
        return false;
      }
      const std::string_view value = flag ? std::string_view{} : std::string_view{argv_[++i]};
      if (!on_option(name, value)) {
        (void)std::fprintf(stderr, "%s: unknown option or bad value: %s%s%s\n", program, std::string(name).c_str(),
                     flag ? "" : " ", std::string(value).c_str());
        return false;
      }
    }
    return true;
  }

 private:
  int argc_;
  char** argv_;
};

/// A SIL node's command line: -h/--help (prints `usage`, exits 0), the SilNodeOptions,
/// then on_option(name, value) for the node's own options. False as CommandLine::parse.
/// `flags`: the node's options that take no value (on_option gets an empty value).
template <typename OnOption>
bool parse_sil_node_command_line(int argc, char** argv, void (*usage)(), SilNodeOptions& common,
                                 std::initializer_list<std::string_view> flags, OnOption&& on_option) {
  const CommandLine command_line(argc, argv);
  command_line.exit_on_help(usage);
  return command_line.parse(flags, [&](std::string_view name, std::string_view value) {
    const OptionUse use = take_sil_node_option(name, value, common);
    if (use != OptionUse::kNotMine) return use == OptionUse::kTaken;
    return on_option(name, value);
  });
}

template <typename OnOption>
bool parse_sil_node_command_line(int argc, char** argv, void (*usage)(), SilNodeOptions& common, OnOption&& on_option) {
  return parse_sil_node_command_line(argc, argv, usage, common, {}, on_option);
}

}  // namespace fc::hal::linux_host
