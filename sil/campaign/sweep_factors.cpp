#include "sil/campaign/sweep_factors.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "sil/experiment/scenario_options.hpp"
#include "sil/plant/sensor_model.hpp"

namespace sil::campaign {
namespace {

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool set(FlightSpec& spec, const char* option, const std::string& value) {
  return apply_scenario_option(option, value, spec) == OptionResult::kTaken;
}

// The position noise is a multiple of the mocap profile's white noise (its wandering bias
// stays the profile's), so the scenario's command line reproduces the step.
bool position_noise(FlightSpec& spec, double k) {
  return set(spec, "--position-noise-m", text(k * SensorProfile::mocap().position_m.white_sigma));
}

double one(const FlightSpec&) { return 1.0; }
double zero(const FlightSpec&) { return 0.0; }

const std::vector<SweepFactor> kFactors = {
    {"mass-scale", "", one, 0.05, false, true, 0.2, 3.0,
     [](FlightSpec& s, double v) { return set(s, "--mass-scale", text(v)); }},
    {"inertia-scale", "", one, 0.1, false, true, 0.2, 5.0,
     [](FlightSpec& s, double v) { return set(s, "--inertia-scale", text(v)); }},
    {"lift-coeff-scale", "", one, 0.05, false, true, 0.3, 2.0,
     [](FlightSpec& s, double v) { return set(s, "--lift-coeff-scale", text(v)); }},
    {"motor-lag-ms", "ms", [](const FlightSpec& s) { return s.scenario.rotor_time_constant_s * 1e3; }, 10.0, false,
     false, 0.0, 300.0, [](FlightSpec& s, double v) { return set(s, "--motor-lag-ms", text(v)); }},
    {"sensor-latency-ms", "ms", [](const FlightSpec& s) { return s.scenario.sensors.latency_s * 1e3; }, 5.0, false,
     false, 0.0, 60.0, [](FlightSpec& s, double v) { return set(s, "--sensor-latency-ms", text(v)); }},
    {"position-noise-scale", "x mocap", one, 2.0, true, false, 1.0, 1024.0, position_noise},
    {"wind-n", "N", zero, 0.5, false, false, 0.0, 40.0,
     [](FlightSpec& s, double v) { return set(s, "--wind", text(v) + ",0,0"); }},
    {"gust-rms-n", "N", zero, 0.25, false, false, 0.0, 10.0,
     [](FlightSpec& s, double v) { return set(s, "--gust-rms-n", text(v)); }},
    {"disturbance-frequency-scale", "", one, 0.25, false, true, 0.25, 10.0,
     [](FlightSpec& s, double v) { return set(s, "--disturbance-frequency-scale", text(v)); }},
    {"disturbance-amplitude-scale", "", one, 0.5, false, false, 1.0, 30.0,
     [](FlightSpec& s, double v) { return set(s, "--disturbance-amplitude-scale", text(v)); }},
    // Halfway through the flight, +x: long enough after the start transient, with time to recover.
    {"kick-m-s", "m/s", zero, 0.5, false, false, 0.0, 20.0,
     [](FlightSpec& s, double v) { return set(s, "--kick", text(0.5 * s.duration_s) + ":" + text(v) + ",0,0"); }},
};

}  // namespace

const std::vector<SweepFactor>& sweep_factors() { return kFactors; }

const SweepFactor* find_sweep_factor(std::string_view name) {
  for (const SweepFactor& f : kFactors) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

double sweep_value(const SweepFactor& factor, double nominal, int direction, int n) {
  if (factor.geometric) return nominal * std::pow(factor.step, direction * n);
  return nominal + direction * n * factor.step;
}

}  // namespace sil::campaign
