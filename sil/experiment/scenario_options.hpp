// The command-line form of a flight scenario, shared by every runner (helix_experiment,
// the campaign, plant_node): one parser, one JSON writer, one reproducing command line,
// so a run drawn by the campaign can be flown again alone from what the campaign printed.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include "sil/experiment/flight_spec.hpp"

namespace sil {

enum class OptionResult { kTaken, kNotMine, kBadValue };

/// Applies one scenario option (--sensor-profile, --motor-lag-ms, --mass-scale, ...; the
/// list is scenario_option_usage()) to the spec. kNotMine and kBadValue leave the spec untouched.
OptionResult apply_scenario_option(std::string_view name, std::string_view value, FlightSpec& spec);

/// The options apply_scenario_option() understands, for usage texts.
const char* scenario_option_usage();

/// Writes the scenario as a JSON object (every option, as flown).
void write_scenario_json(std::FILE* f, const FlightSpec& spec);

/// The options that reproduce this spec's scenario, e.g. "--mass-scale 1.1 --seed 7".
std::string scenario_command_line(const FlightSpec& spec);

}  // namespace sil
