#include "sil/experiment/summary_report.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

#include "sil/experiment/closed_loop_flight.hpp"
#include "sil/experiment/scenario_options.hpp"

namespace sil {
namespace {

/// Every place this project departs from the printed paper; docs/derivation.md has the
/// derivation and measured effect of each.
struct Deviation {
  const char* id;
  const char* text;
};
constexpr Deviation kDeviations[] = {
    {"errata", "Equations corrected per ERRATA.md: Y_L uses (a_zu - g), theta_E = atan((a_xu c_psi + a_yu s_psi)/(a_zu - g)), "
               "e_ddot on the left of the position error dynamics, tau (not tau_d) and the sign of f_A, the mixer's yaw "
               "column, l_p2 = 3 p^2 - w^2, eta and x_E in the ESO."},
    {"bndic-sign", "BNDIC position law printed with +k_d e_dot + k_p e (unstable); implemented with negative feedback."},
    {"sampling", "Attitude loop at 1 kHz, position loop at 200 Hz, observers discretised with explicit Euler; the "
                 "paper is continuous-time."},
    {"command-filter", "Second-order command filter (40 rad/s, zeta 1) on the attitude reference; its rate and "
                       "acceleration are fed forward to the attitude law and the HOSM (all four controllers)."},
    {"limits", "Tilt limit, lift range [0.25, 2.5] m g and rotor-speed range [60, 500] rad/s; observers are fed the "
               "post-limit acceleration and the torque of the clamped rotors."},
    {"observer-init", "Observer states start from the first measurement, not from zero."},
    {"ppc-domain", "Outside |e| < 0.999 rho the PPC transform is clamped and that axis falls back to NDIC+HDO."},
    {"bndic-differentiator", "BNDIC's attitude-error rate from a backward difference through a 5 ms low-pass."},
    {"feasible-envelope", "Envelope decay rates h = (0.25, 0.6, 0.7) 1/s in the 'feasible' runs: the paper's h cannot "
                          "be kept from the paper's initial state by a vehicle that must tilt to accelerate."},
    {"torque-disturbance", "tau_d read as a torque in N m (inside the 1/I bracket), so it is -sin(0.2 pi t) rad/s^2."},
};

void put_array(std::FILE* f, const std::array<double, 3>& v) {
  std::fprintf(f, "[%.6g, %.6g, %.6g]", v[0], v[1], v[2]);
}

void put_optional_array(std::FILE* f, const std::optional<std::array<double, 3>>& v) {
  if (v) {
    put_array(f, *v);
  } else {
    std::fputs("null", f);
  }
}

void put_json_string(std::FILE* f, std::string_view s) {
  std::fputc('"', f);
  for (char c : s) {
    if (c == '"' || c == '\\') std::fputc('\\', f);
    std::fputc(c, f);
  }
  std::fputc('"', f);
}

}  // namespace

bool write_summary_json(const std::string& path, double duration_s, const std::vector<RunRecord>& runs) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "{\"scenario\": \"helix\", \"duration_s\": %.3f, \"window_s\": [%.1f, %.1f],\n \"runs\": [\n",
               duration_s, kWindowStart_s, kWindowEnd_s);
  for (std::size_t n = 0; n < runs.size(); ++n) {
    const RunRecord& r = runs[n];
    const RunSummary& s = r.summary;
    std::fprintf(f, "  {\"controller\": \"%s\", \"precision\": \"%s\", \"envelope\": \"%s\", \"csv\": ",
                 std::string(fc::position_law_name(r.spec.controller)).c_str(), precision_name(r.spec.precision),
                 envelope_name(r.spec.envelope));
    put_json_string(f, r.csv_name);
    std::fprintf(f, ",\n   \"envelope_h\": ");
    put_array(f, r.spec.decay_rates_1_s);
    std::fprintf(f, ", \"tilt_limit_deg\": %.3g, \"schedule\": \"%s\", \"through_can_codec\": %s, \"state_codec\": \"%s\", \"torque_reading\": \"%s\",\n   \"max_abs_err_window_m\": ",
                 r.spec.tilt_limit_deg, r.spec.position_loop_deferred ? "position-deferred" : "position-first",
                 r.spec.through_can_codec ? "true" : "false",
                 !r.spec.through_can_codec ? "none" : r.spec.classic_state_codec ? "classic" : "fd",
                 r.spec.scenario.disturbances.torque_reading == TorqueDisturbanceReading::kTorque ? "torque"
                                                                                         : "angular-acceleration");
    if (s.window_flown) {
      put_array(f, s.max_abs_err_window_m);
    } else {
      std::fputs("null", f);  // the run ended before the window did
    }
    std::fprintf(f, ", \"window_flown\": %s, \"rms_err_m\": ", s.window_flown ? "true" : "false");
    put_array(f, s.rms_err_m);
    std::fprintf(f, ",\n   \"envelope_violations\": %llu, \"first_violation_s\": [",
                 static_cast<unsigned long long>(s.envelope_violations));
    for (std::size_t i = 0; i < 3; ++i) {
      if (s.first_violation_s[i]) {
        std::fprintf(f, "%s%.3f", i ? ", " : "", *s.first_violation_s[i]);
      } else {
        std::fprintf(f, "%snull", i ? ", " : "");
      }
    }
    std::fprintf(f, "], \"max_err_over_rho\": ");
    put_array(f, s.max_err_over_rho);
    std::fprintf(f,
                 ",\n   \"finite\": %s, \"max_tilt_deg\": %.4g, \"rotor_speed_min_rad_s\": %.5g, "
                 "\"rotor_speed_max_rad_s\": %.5g, \"wall_time_s\": %.4f,\n",
                 s.finite ? "true" : "false", s.max_tilt_deg, s.rotor_speed_min_rad_s, s.rotor_speed_max_rad_s,
                 s.wall_time_s);
    std::fprintf(f, "   \"window_err_m\": ");
    put_optional_array(f, s.window_err_m);
    std::fprintf(f, ", \"final_window_err_m\": ");
    put_optional_array(f, s.final_window_err_m);
    std::fprintf(f, ", \"tumbled\": %s, \"first_tumble_s\": ", s.tumbled ? "true" : "false");
    if (s.first_tumble_s) {
      std::fprintf(f, "%.3f", *s.first_tumble_s);
    } else {
      std::fputs("null", f);
    }
    std::fprintf(f, ", \"max_true_tilt_deg\": %.4g, \"true_tilt_over_limit_ticks\": %llu,\n", s.max_tilt_deg,
                 static_cast<unsigned long long>(s.true_tilt_over_limit_ticks));
    std::fprintf(f, "   \"limit_counts\": {\"tilt_limited\": %u, \"lift_limited\": %u, \"envelope_clamped\": %u, "
                 "\"mixer_saturated\": %u},\n",
                 s.limit_counts.tilt_limited, s.limit_counts.lift_limited, s.limit_counts.envelope_clamped,
                 s.limit_counts.mixer_saturated);
    // Before "scenario" (it was written after the key, which made a fixed run's summary.json invalid JSON).
    if (s.fixed_overflow_count) std::fprintf(f, "   \"fixed_overflow_count\": %u,\n", *s.fixed_overflow_count);
    std::fputs("   \"scenario\": ", f);
    write_scenario_json(f, r.spec);
    std::fprintf(f, "}%s\n", n + 1 < runs.size() ? "," : "");
  }
  std::fprintf(f, " ],\n \"deviations\": [\n");
  const std::size_t count = sizeof(kDeviations) / sizeof(kDeviations[0]);
  for (std::size_t n = 0; n < count; ++n) {
    std::fprintf(f, "  {\"id\": ");
    put_json_string(f, kDeviations[n].id);
    std::fprintf(f, ", \"text\": ");
    put_json_string(f, kDeviations[n].text);
    std::fprintf(f, "}%s\n", n + 1 < count ? "," : "");
  }
  std::fprintf(f, " ]}\n");
  return std::fclose(f) == 0;
}

void print_table(const std::vector<RunRecord>& runs) {
  std::printf("\n%-13s %-6s %-8s | %-26s | %-26s | %-9s %-22s | %-5s %-6s\n", "controller", "prec", "envelope",
              "max|e| 18-22 s [mm] x y z", "rms e [mm] x y z", "env.viol", "first violation [s]", "tilt", "finite");
  for (const RunRecord& r : runs) {
    const RunSummary& s = r.summary;
    char first[64];
    char parts[3][12];
    for (std::size_t i = 0; i < 3; ++i) {
      if (s.first_violation_s[i]) {
        std::snprintf(parts[i], sizeof parts[i], "%.3f", *s.first_violation_s[i]);
      } else {
        std::snprintf(parts[i], sizeof parts[i], "-");
      }
    }
    std::snprintf(first, sizeof first, "%s %s %s", parts[0], parts[1], parts[2]);
    char window[40];
    if (s.window_err_m) {
      const std::array<double, 3>& w = *s.window_err_m;
      const bool band_ok = w[0] < 0.01 && w[1] < 0.01 && w[2] < 0.01;
      std::snprintf(window, sizeof window, "%7.2f %7.2f %7.2f %s", 1e3 * w[0], 1e3 * w[1], 1e3 * w[2],
                    band_ok ? "in " : "OUT");
    } else {
      std::snprintf(window, sizeof window, "%-27s", "  (window not flown)");
    }
    std::printf("%-13s %-6s %-8s | %s | %7.1f %7.1f %7.1f  | %-9llu %-22s | %5.1f %-6s%s\n",
                std::string(fc::position_law_name(r.spec.controller)).c_str(), precision_name(r.spec.precision),
                envelope_name(r.spec.envelope), window, 1e3 * s.rms_err_m[0], 1e3 * s.rms_err_m[1],
                1e3 * s.rms_err_m[2], static_cast<unsigned long long>(s.envelope_violations), first, s.max_tilt_deg,
                s.finite ? "yes" : "NO", s.tumbled ? " TUMBLED" : "");
  }
  std::printf("\n'in'/'OUT': every axis inside/outside the +-10 mm band between 18 s and 22 s.\n");
  bool header = false;
  for (const RunRecord& r : runs) {
    if (!r.summary.estimator) continue;
    if (!header) {
      std::printf("\nflown on the estimate (docs/estimation.md); errors of the estimator's output against the truth:\n"
                  "controller    prec   envelope | rms pos [mm] x y z     | max pos [mm] x y z     | rms vel [mm/s] x y z "
                  "| rms att [deg] | gated pos/att | resets | bias err [deg/s] x y z\n");
      header = true;
    }
    const EstimatorAccuracy& e = *r.summary.estimator;
    std::printf("%-13s %-6s %-8s | %6.3f %6.3f %6.3f   | %6.3f %6.3f %6.3f   | %6.2f %6.2f %6.2f  | %8.4f      | %5u/%-5u   | %4u   "
                "| %8.5f %8.5f %8.5f\n",
                std::string(fc::position_law_name(r.spec.controller)).c_str(), precision_name(r.spec.precision),
                envelope_name(r.spec.envelope), 1e3 * e.rms_position_err_m[0], 1e3 * e.rms_position_err_m[1],
                1e3 * e.rms_position_err_m[2], 1e3 * e.max_position_err_m[0], 1e3 * e.max_position_err_m[1],
                1e3 * e.max_position_err_m[2], 1e3 * e.rms_velocity_err_m_s[0], 1e3 * e.rms_velocity_err_m_s[1],
                1e3 * e.rms_velocity_err_m_s[2], e.rms_attitude_err_rad * 180.0 / 3.14159265358979323846,
                e.position_gated, e.attitude_gated, e.position_resets,
                e.final_gyro_bias_err_rad_s[0] * 180.0 / 3.14159265358979323846,
                e.final_gyro_bias_err_rad_s[1] * 180.0 / 3.14159265358979323846,
                e.final_gyro_bias_err_rad_s[2] * 180.0 / 3.14159265358979323846);
  }
  for (const RunRecord& r : runs) {
    if (!r.summary.pose_gap) continue;
    const PoseGapReport& g = *r.summary.pose_gap;
    std::printf("\npose dropout %.3f s from %.3f s, %s (docs/estimation.md, \"Pose dropout\"):\n"
                "  estimate drift over the gap, max |est - truth|: position %.3f / %.3f / %.3f mm, velocity %.2f / %.2f / %.2f mm/s\n"
                "  filter position sigma: %.3f / %.3f / %.3f mm before, %.3f / %.3f / %.3f mm at the gap's end\n",
                g.length_s, g.start_s, std::string(fc::position_law_name(r.spec.controller)).c_str(),
                1e3 * g.max_position_drift_m[0], 1e3 * g.max_position_drift_m[1], 1e3 * g.max_position_drift_m[2],
                1e3 * g.max_velocity_drift_m_s[0], 1e3 * g.max_velocity_drift_m_s[1], 1e3 * g.max_velocity_drift_m_s[2],
                1e3 * g.position_sigma_before_m[0], 1e3 * g.position_sigma_before_m[1], 1e3 * g.position_sigma_before_m[2],
                1e3 * g.position_sigma_at_end_m[0], 1e3 * g.position_sigma_at_end_m[1], 1e3 * g.position_sigma_at_end_m[2]);
    if (g.first_fix_s) {
      std::printf("  first fix accepted at %.3f s (NIS %.2f, %u gated before it); output step on it (truth's motion removed) "
                  "%.3f / %.3f / %.3f mm\n",
                  *g.first_fix_s, g.first_fix_nis, g.gated_after_gap, 1e3 * g.recovery_position_step_m[0],
                  1e3 * g.recovery_position_step_m[1], 1e3 * g.recovery_position_step_m[2]);
    } else {
      std::printf("  no fix accepted after the gap\n");
    }
    std::printf("  true max |e| over [start, end + 1 s]: %.3f / %.3f / %.3f mm; over the same length before: %.3f / %.3f / %.3f mm\n"
                "  largest tick-to-tick command step, 50 ms from the first fix / the 1 s before the gap: rotor %.3f / %.3f rad/s, "
                "lift %.4f / %.4f N, attitude reference %.5f / %.5f rad\n",
                1e3 * g.tracking_err_gap_m[0], 1e3 * g.tracking_err_gap_m[1], 1e3 * g.tracking_err_gap_m[2],
                1e3 * g.tracking_err_before_m[0], 1e3 * g.tracking_err_before_m[1], 1e3 * g.tracking_err_before_m[2],
                g.rotor_step_recovery_rad_s, g.rotor_step_before_rad_s, g.lift_step_recovery_N, g.lift_step_before_N,
                g.attitude_ref_step_recovery_rad, g.attitude_ref_step_before_rad);
  }
  for (const auto& r : runs) {
    if (!r.summary.fixed_overflow_count) continue;
    std::printf("fixed-point saturations (overflow counter), %s %s: %u\n",
                std::string(fc::position_law_name(r.spec.controller)).c_str(), envelope_name(r.spec.envelope),
                *r.summary.fixed_overflow_count);
  }
}

}  // namespace sil
