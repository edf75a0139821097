#include "sil/experiment/scenario_options.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "hal/linux/command_line.hpp"

namespace sil {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t at = s.find(sep, start);
    const std::size_t end = at == std::string_view::npos ? s.size() : at;
    parts.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool finite_number(std::string_view text, double& out) {
  return fc::hal::linux_host::to_double(text, out) && std::isfinite(out);
}

bool non_negative(std::string_view text, double& out) { return finite_number(text, out) && out >= 0.0; }
bool positive(std::string_view text, double& out) { return finite_number(text, out) && out > 0.0; }

bool vector3(std::string_view text, std::array<double, 3>& out) {
  const std::vector<std::string_view> parts = split(text, ',');
  if (parts.size() != 3) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!finite_number(parts[i], out[i])) return false;
  }
  return true;
}

/// "T:X,Y,Z" (or "T" alone when the vector is optional).
bool time_and_vector(std::string_view text, double& time_s, std::array<double, 3>& v, bool vector_optional) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return vector_optional && non_negative(text, time_s);
  return non_negative(text.substr(0, colon), time_s) && vector3(text.substr(colon + 1), v);
}

bool channel_sigma(std::string_view text, double scale, SensorChannelNoise& c) {
  double v = 0.0;
  if (!non_negative(text, v)) return false;
  c.white_sigma = v * scale;
  return true;
}

void put3(std::FILE* f, const std::array<double, 3>& v) { std::fprintf(f, "[%.9g, %.9g, %.9g]", v[0], v[1], v[2]); }

void put_channel(std::FILE* f, const char* name, const SensorChannelNoise& c) {
  std::fprintf(f, "\"%s\": {\"white_sigma\": %.9g, \"bias_sigma\": %.9g, \"bias_time_constant_s\": %.9g}", name,
               c.white_sigma, c.bias_sigma, c.bias_time_constant_s);
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string triple(const std::array<double, 3>& v) { return number(v[0]) + "," + number(v[1]) + "," + number(v[2]); }

}  // namespace

namespace {
OptionResult apply_scenario_option_in_place(std::string_view name, std::string_view value, FlightSpec& spec);
}  // namespace

const char* scenario_option_usage() {
  return "  scenario (docs/plant-realism.md; every effect off by default = the paper's experiment):\n"
         "    --config paper|flight|flight-decoupled  controller configuration (default paper)\n"
         "    --reference paper-helix|helix|lemniscate|hover|waypoints   (default paper-helix)\n"
         "    --sensor-profile ideal|mocap|harsh\n"
         "    --position-noise-m S  --velocity-noise-m-s S  --attitude-noise-deg S  --rate-noise-deg-s S\n"
         "    --sensor-latency-ms MS  --sensor-period-ms MS      (overrides of the profile's values)\n"
         "    --motor-lag-ms MS  --motor-accel-limit RAD_S2       rotor first-order lag and rate limit\n"
         "    --mass-scale K  --inertia-scale K|KX,KY,KZ  --lift-coeff-scale K  --yaw-coeff-scale K\n"
         "    --drag-scale K  --lift-decay-per-s R               plant vs the controller's model\n"
         "    --wind FX,FY,FZ  --wind-step T:FX,FY,FZ  --gust-rms-n S   (N, inertial, z down)\n"
         "    --disturbance-frequency-scale K  --disturbance-amplitude-scale K\n"
         "    --glitch T[:DX,DY,DZ]  --dropout T:LENGTH  --kick T[:VX,VY,VZ]\n"
         "    --initial-offset X,Y,Z  --initial-velocity VX,VY,VZ  --seed N\n"
         "  onboard estimation (docs/estimation.md):\n"
         "    --state-source truth|estimator   fly on the (sensed) truth, or on the estimator fed by\n"
         "                                     the IMU and the motion-capture pose (default truth)\n"
         "    --imu icm42688p|ideal  --imu-gyro-noise-scale K  --imu-accel-noise-scale K\n"
         "    --pose-rate-hz F  --pose-latency-ms MS  --pose-position-noise-m S  --pose-attitude-noise-deg S\n"
         "    --pose-dropout-probability P     (per frame)\n"
         "    --estimator-latency-ms MS        latency the estimator compensates (default: the pose's)\n";
}

OptionResult apply_scenario_option(std::string_view name, std::string_view value, FlightSpec& spec) {
  // Applied to a copy, kept only when taken: most options parse into the spec, then check
  // the range (and a vector can fail on its third component), so a refused value used to
  // stay behind (found by tests/fuzz).
  FlightSpec candidate = spec;
  const OptionResult result = apply_scenario_option_in_place(name, value, candidate);
  if (result == OptionResult::kTaken) spec = std::move(candidate);
  return result;
}

namespace {

OptionResult apply_scenario_option_in_place(std::string_view name, std::string_view value, FlightSpec& spec) {
  VehicleScenario& s = spec.scenario;
  SensorProfile& sensors = s.sensors;
  double v = 0.0;
  bool ok = true;
  if (name == "--reference") {
    ok = fc::parse_reference_kind(value, spec.reference);
  } else if (name == "--config") {
    ok = parse_profile_name(value, spec.profile);
  } else if (name == "--sensor-profile") {
    ok = sensor_profile_from_name(value, sensors);
  } else if (name == "--position-noise-m") {
    ok = channel_sigma(value, 1.0, sensors.position_m);
  } else if (name == "--velocity-noise-m-s") {
    ok = channel_sigma(value, 1.0, sensors.velocity_m_s);
  } else if (name == "--attitude-noise-deg") {
    ok = channel_sigma(value, kDeg, sensors.attitude_rad);
  } else if (name == "--rate-noise-deg-s") {
    ok = channel_sigma(value, kDeg, sensors.body_rate_rad_s);
  } else if (name == "--sensor-latency-ms") {
    ok = non_negative(value, v) && v < 1000.0 * 0.063;
    if (ok) sensors.latency_s = v * 1e-3;
  } else if (name == "--sensor-period-ms") {
    ok = finite_number(value, v) && v >= 1.0 && v <= 1000.0;
    if (ok) sensors.sample_period_s = v * 1e-3;
  } else if (name == "--motor-lag-ms") {
    ok = non_negative(value, v) && v <= 1000.0;
    if (ok) s.rotor_time_constant_s = v * 1e-3;
  } else if (name == "--motor-accel-limit") {
    ok = non_negative(value, v);
    if (ok) s.rotor_accel_limit_rad_s2 = v;
  } else if (name == "--mass-scale") {
    ok = positive(value, s.scales.mass);
  } else if (name == "--inertia-scale") {
    if (value.find(',') != std::string_view::npos) {
      ok = vector3(value, s.scales.inertia) && s.scales.inertia[0] > 0 && s.scales.inertia[1] > 0 &&
           s.scales.inertia[2] > 0;
    } else {
      ok = positive(value, v);
      if (ok) s.scales.inertia = {v, v, v};
    }
  } else if (name == "--lift-coeff-scale") {
    ok = positive(value, s.scales.lift_coeff);
  } else if (name == "--yaw-coeff-scale") {
    ok = positive(value, s.scales.yaw_coeff);
  } else if (name == "--drag-scale") {
    ok = non_negative(value, s.scales.drag);
  } else if (name == "--lift-decay-per-s") {
    ok = non_negative(value, s.lift_decay_per_s) && s.lift_decay_per_s < 0.1;
  } else if (name == "--wind") {
    ok = vector3(value, s.wind.constant_N);
  } else if (name == "--wind-step") {
    ok = time_and_vector(value, s.wind.step_time_s, s.wind.step_N, false);
  } else if (name == "--gust-rms-n") {
    ok = non_negative(value, s.wind.gust_rms_N);
  } else if (name == "--disturbance-frequency-scale") {
    ok = positive(value, v);
    if (ok) s.disturbances.force_frequency_scale = s.disturbances.torque_frequency_scale = v;
  } else if (name == "--disturbance-amplitude-scale") {
    ok = non_negative(value, v);
    if (ok) s.disturbances.force_scale = s.disturbances.torque_scale = v;
  } else if (name == "--glitch") {
    ok = time_and_vector(value, s.faults.glitch_time_s, s.faults.glitch_position_m, true);
  } else if (name == "--dropout") {
    const std::size_t colon = value.find(':');
    ok = colon != std::string_view::npos && non_negative(value.substr(0, colon), s.faults.dropout_start_s) &&
         non_negative(value.substr(colon + 1), s.faults.dropout_length_s);
  } else if (name == "--kick") {
    ok = time_and_vector(value, s.faults.kick_time_s, s.faults.kick_m_s, true);
  } else if (name == "--initial-offset") {
    ok = vector3(value, s.initial_offset_m);
  } else if (name == "--initial-velocity") {
    ok = vector3(value, s.initial_velocity_m_s);
  } else if (name == "--state-source") {
    ok = value == "truth" || value == "estimator";
    if (ok) spec.state_source = value == "truth" ? StateSource::kTruth : StateSource::kEstimator;
  } else if (name == "--estimator-latency-ms") {
    ok = non_negative(value, v) && v <= 32.0;
    if (ok) spec.estimator_pose_latency_ms = v;
  } else if (name == "--imu") {
    ok = value == "icm42688p" || value == "ideal";
    if (ok) s.imu = value == "ideal" ? ImuParams::ideal() : ImuParams::icm42688p();
  } else if (name == "--imu-gyro-noise-scale") {
    ok = non_negative(value, v);
    if (ok) s.imu.gyro.noise_density_per_rt_hz = ImuParams::icm42688p().gyro.noise_density_per_rt_hz * v;
  } else if (name == "--imu-accel-noise-scale") {
    ok = non_negative(value, v);
    if (ok) s.imu.accel.noise_density_per_rt_hz = ImuParams::icm42688p().accel.noise_density_per_rt_hz * v;
  } else if (name == "--pose-rate-hz") {
    ok = positive(value, v) && v <= 1000.0;
    if (ok) s.pose.frame_period_s = 1.0 / v;
  } else if (name == "--pose-latency-ms") {
    ok = non_negative(value, v) && v <= 32.0;
    if (ok) s.pose.latency_s = v * 1e-3;
  } else if (name == "--pose-position-noise-m") {
    ok = channel_sigma(value, 1.0, s.pose.position_m);
  } else if (name == "--pose-attitude-noise-deg") {
    ok = channel_sigma(value, kDeg, s.pose.attitude_rad);
  } else if (name == "--pose-dropout-probability") {
    ok = non_negative(value, v) && v <= 1.0;
    if (ok) s.pose.dropout_probability = v;
  } else if (name == "--seed") {
    long n = 0;
    ok = fc::hal::linux_host::to_long(value, 0, 2'000'000'000'000L, n);
    if (ok) s.seed = static_cast<std::uint64_t>(n);
  } else {
    return OptionResult::kNotMine;
  }
  return ok ? OptionResult::kTaken : OptionResult::kBadValue;
}

}  // namespace

void write_scenario_json(std::FILE* f, const FlightSpec& spec) {
  const VehicleScenario& s = spec.scenario;
  std::fprintf(f, "{\"config\": \"%s\", \"reference\": \"%s\", \"seed\": %llu, \"sensors\": {",
               profile_name(spec.profile), std::string(fc::reference_kind_name(spec.reference)).c_str(),
               static_cast<unsigned long long>(s.seed));
  put_channel(f, "position_m", s.sensors.position_m);
  std::fputs(", ", f);
  put_channel(f, "velocity_m_s", s.sensors.velocity_m_s);
  std::fputs(", ", f);
  put_channel(f, "attitude_rad", s.sensors.attitude_rad);
  std::fputs(", ", f);
  put_channel(f, "body_rate_rad_s", s.sensors.body_rate_rad_s);
  std::fprintf(f, ", \"latency_s\": %.9g, \"sample_period_s\": %.9g},\n    \"motor_lag_s\": %.9g, "
               "\"motor_accel_limit_rad_s2\": %.9g, \"mass_scale\": %.9g, \"inertia_scale\": ",
               s.sensors.latency_s, s.sensors.sample_period_s, s.rotor_time_constant_s, s.rotor_accel_limit_rad_s2,
               s.scales.mass);
  put3(f, s.scales.inertia);
  std::fprintf(f, ", \"lift_coeff_scale\": %.9g, \"yaw_coeff_scale\": %.9g, \"drag_scale\": %.9g, "
               "\"lift_decay_per_s\": %.9g,\n    \"wind_N\": ",
               s.scales.lift_coeff, s.scales.yaw_coeff, s.scales.drag, s.lift_decay_per_s);
  put3(f, s.wind.constant_N);
  std::fprintf(f, ", \"wind_step_time_s\": ");
  if (s.wind.step_time_s >= 0.0) {
    std::fprintf(f, "%.9g, \"wind_step_N\": ", s.wind.step_time_s);
    put3(f, s.wind.step_N);
  } else {
    std::fputs("null, \"wind_step_N\": null", f);
  }
  std::fprintf(f, ", \"gust_rms_N\": %.9g, \"disturbance_frequency_scale\": %.9g, "
               "\"disturbance_amplitude_scale\": %.9g,\n    ",
               s.wind.gust_rms_N, s.disturbances.force_frequency_scale, s.disturbances.force_scale);
  const FaultSchedule& fl = s.faults;
  if (fl.glitch_time_s >= 0.0) {
    std::fprintf(f, "\"glitch\": {\"time_s\": %.9g, \"position_m\": ", fl.glitch_time_s);
    put3(f, fl.glitch_position_m);
    std::fputs("}, ", f);
  } else {
    std::fputs("\"glitch\": null, ", f);
  }
  if (fl.dropout_start_s >= 0.0) {
    std::fprintf(f, "\"dropout\": {\"start_s\": %.9g, \"length_s\": %.9g}, ", fl.dropout_start_s, fl.dropout_length_s);
  } else {
    std::fputs("\"dropout\": null, ", f);
  }
  if (fl.kick_time_s >= 0.0) {
    std::fprintf(f, "\"kick\": {\"time_s\": %.9g, \"velocity_m_s\": ", fl.kick_time_s);
    put3(f, fl.kick_m_s);
    std::fputs("}, ", f);
  } else {
    std::fputs("\"kick\": null, ", f);
  }
  std::fputs("\"initial_offset_m\": ", f);
  put3(f, s.initial_offset_m);
  std::fputs(", \"initial_velocity_m_s\": ", f);
  put3(f, s.initial_velocity_m_s);
  std::fputs("}", f);
}

std::string scenario_command_line(const FlightSpec& spec) {
  const VehicleScenario& s = spec.scenario;
  const SensorProfile& p = s.sensors;
  std::string out = std::string("--config ") + profile_name(spec.profile) + " --reference " +
                    std::string(fc::reference_kind_name(spec.reference));
  auto add = [&out](const char* name, const std::string& value) { out += std::string(" ") + name + " " + value; };
  // The noise is written channel by channel so that a non-named profile reproduces too;
  // biases come only from named profiles, so the profile is named first when it matches one.
  for (const char* name : {"mocap", "harsh"}) {
    SensorProfile named;
    sensor_profile_from_name(name, named);
    if (named.position_m.bias_sigma == p.position_m.bias_sigma && p.position_m.bias_sigma > 0.0) {
      add("--sensor-profile", name);
    }
  }
  add("--position-noise-m", number(p.position_m.white_sigma));
  add("--velocity-noise-m-s", number(p.velocity_m_s.white_sigma));
  add("--attitude-noise-deg", number(p.attitude_rad.white_sigma / kDeg));
  add("--rate-noise-deg-s", number(p.body_rate_rad_s.white_sigma / kDeg));
  add("--sensor-latency-ms", number(p.latency_s * 1e3));
  add("--sensor-period-ms", number(p.sample_period_s * 1e3));
  add("--motor-lag-ms", number(s.rotor_time_constant_s * 1e3));
  add("--motor-accel-limit", number(s.rotor_accel_limit_rad_s2));
  add("--mass-scale", number(s.scales.mass));
  add("--inertia-scale", triple(s.scales.inertia));
  add("--lift-coeff-scale", number(s.scales.lift_coeff));
  add("--yaw-coeff-scale", number(s.scales.yaw_coeff));
  add("--drag-scale", number(s.scales.drag));
  add("--lift-decay-per-s", number(s.lift_decay_per_s));
  add("--wind", triple(s.wind.constant_N));
  if (s.wind.step_time_s >= 0.0) add("--wind-step", number(s.wind.step_time_s) + ":" + triple(s.wind.step_N));
  add("--gust-rms-n", number(s.wind.gust_rms_N));
  add("--disturbance-frequency-scale", number(s.disturbances.force_frequency_scale));
  add("--disturbance-amplitude-scale", number(s.disturbances.force_scale));
  const FaultSchedule& f = s.faults;
  if (f.glitch_time_s >= 0.0) add("--glitch", number(f.glitch_time_s) + ":" + triple(f.glitch_position_m));
  if (f.dropout_start_s >= 0.0) add("--dropout", number(f.dropout_start_s) + ":" + number(f.dropout_length_s));
  if (f.kick_time_s >= 0.0) add("--kick", number(f.kick_time_s) + ":" + triple(f.kick_m_s));
  add("--initial-offset", triple(s.initial_offset_m));
  add("--initial-velocity", triple(s.initial_velocity_m_s));
  add("--seed", std::to_string(s.seed));
  if (spec.state_source == StateSource::kEstimator) {
    // Only for runs on the estimate, so every truth-fed command line stays as it was. The
    // IMU is named by part (its per-unit errors come from the seed); noise scales are not
    // reproduced here.
    add("--state-source", "estimator");
    add("--pose-rate-hz", number(1.0 / s.pose.frame_period_s));
    add("--pose-latency-ms", number(s.pose.latency_s * 1e3));
    add("--pose-position-noise-m", number(s.pose.position_m.white_sigma));
    add("--pose-attitude-noise-deg", number(s.pose.attitude_rad.white_sigma / kDeg));
    add("--pose-dropout-probability", number(s.pose.dropout_probability));
    if (spec.estimator_pose_latency_ms >= 0.0) add("--estimator-latency-ms", number(spec.estimator_pose_latency_ms));
  }
  return out;
}

}  // namespace sil
