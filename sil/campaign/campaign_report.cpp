#include "sil/campaign/campaign_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "sil/campaign/campaign_statistics.hpp"
#include "sil/campaign/json_output.hpp"
#include "sil/experiment/scenario_options.hpp"

namespace sil::campaign {
namespace {

/// What the writers print as null (JSON) or an empty field (CSV).
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File open_for_writing(const std::string& path) { return {std::fopen(path.c_str(), "w"), &std::fclose}; }

const char* controller_name(const CampaignSpec& spec, std::size_t c) {
  return fc::position_law_name(spec.controllers[c]).data();
}
const char* config_name(const CampaignSpec& spec, std::size_t k) { return profile_name(spec.configs[k]); }

void put_quantiles(std::FILE* f, const std::optional<Quantiles>& q, bool with_median) {
  if (!q) {
    std::fputs("null", f);
    return;
  }
  std::fprintf(f, "{\"count\": %zu, ", q->count);
  if (with_median) {
    std::fputs("\"p50\": ", f);
    put_number(f, q->p50);
    std::fputs(", ", f);
  }
  std::fputs("\"p95\": ", f);
  put_number(f, q->p95);
  std::fputs(", \"max\": ", f);
  put_number(f, q->max);
  std::fputs("}", f);
}

void put_header(std::FILE* f, const CampaignSpec& spec) {
  std::fprintf(f, "{\n  \"schema\": \"ppcfc-campaign-summary/1\",\n  \"seed\": %llu,\n  \"runs\": %zu,\n"
               "  \"profile\": \"%s\",\n  \"precision\": \"%s\",\n  \"state_source\": \"%s\",\n  \"schedule\": \"%s\",\n"
               "  \"envelope\": \"feasible\",\n  \"duration_s\": ",
               static_cast<unsigned long long>(spec.seed), spec.runs, draw_profile_name(spec.profile),
               precision_name(spec.precision), state_source_name(spec.state_source),
               spec.position_loop_deferred ? "position-deferred" : "position-first");
  put_number(f, spec.duration_s);
  std::fputs(",\n  \"controllers\": [", f);
  for (std::size_t c = 0; c < spec.controllers.size(); ++c) std::fprintf(f, "%s\"%s\"", c ? ", " : "", controller_name(spec, c));
  std::fputs("],\n  \"configs\": [", f);
  for (std::size_t k = 0; k < spec.configs.size(); ++k) std::fprintf(f, "%s\"%s\"", k ? ", " : "", config_name(spec, k));
  std::fputs("],\n", f);
}

void put_statistics(std::FILE* f, const CampaignResults& r) {
  std::fputs("  \"statistics\": [", f);
  bool first = true;
  for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) {
    for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
      const ControllerStatistics s = statistics_for(r, c, k);
      std::fprintf(f, "%s\n    {\"controller\": \"%s\", \"config\": \"%s\", \"runs\": %zu, \"tumbles\": %zu, "
                   "\"non_finite\": %zu, \"envelope_held\": %zu,\n     \"window_err_m\": ",
                   first ? "" : ",", controller_name(r.spec, c), config_name(r.spec, k), s.runs, s.tumbles,
                   s.non_finite, s.envelope_held);
      first = false;
      put_quantiles(f, s.window_err_m, true);
      std::fputs(",\n     \"final_window_err_m\": ", f);
      put_quantiles(f, s.final_window_err_m, true);
      std::fputs(",\n     \"max_true_tilt_deg\": ", f);
      put_quantiles(f, s.max_true_tilt_deg, false);
      if (s.fixed_overflows) {
        std::fprintf(f, ",\n     \"fixed_overflows\": %llu, \"runs_with_fixed_overflow\": %zu}",
                     static_cast<unsigned long long>(*s.fixed_overflows), *s.runs_with_fixed_overflow);
      } else {
        std::fputs(",\n     \"fixed_overflows\": null, \"runs_with_fixed_overflow\": null}", f);
      }
    }
  }
  std::fputs("\n  ],\n", f);
}

void put_flight(std::FILE* f, const CampaignSpec& spec, std::size_t c, std::size_t k, const FlightOutcome& o) {
  std::fprintf(f, "\n       {\"controller\": \"%s\", \"config\": \"%s\", \"window_err_m\": ", controller_name(spec, c),
               config_name(spec, k));
  put_triple(f, o.window_err_m);
  std::fputs(", \"final_window_err_m\": ", f);
  put_triple(f, o.final_window_err_m);
  std::fprintf(f, ",\n        \"envelope_violations\": %llu, \"finite\": %s, \"tumbled\": %s, \"first_tumble_s\": ",
               static_cast<unsigned long long>(o.envelope_violations), o.finite ? "true" : "false",
               o.tumbled ? "true" : "false");
  put_optional(f, o.first_tumble_s);
  std::fputs(", \"max_true_tilt_deg\": ", f);
  put_number(f, o.max_true_tilt_deg);
  const LimitCounts& l = o.limit_counts;
  std::fprintf(f, ",\n        \"limit_counts\": {\"tilt_limited\": %u, \"lift_limited\": %u, \"envelope_clamped\": %u, "
               "\"mixer_saturated\": %u},\n        \"fixed_overflow_count\": ",
               l.tilt_limited, l.lift_limited, l.envelope_clamped, l.mixer_saturated);
  if (o.fixed_overflow_count) {
    std::fprintf(f, "%u}", *o.fixed_overflow_count);
  } else {
    std::fputs("null}", f);
  }
}

void put_draw(std::FILE* f, const CampaignResults& r, std::size_t d) {
  const Draw& draw = r.draws[d];
  bool reference_applied = false;
  const FlightSpec spec =
      flight_spec_for(r.spec, draw, r.spec.controllers.front(), r.spec.configs.front(), &reference_applied);
  std::fprintf(f, "    {\"index\": %zu, \"seed\": %llu, \"reference\": \"%s\", \"reference_applied\": %s,\n"
               "     \"scenario\": ",
               draw.index, static_cast<unsigned long long>(draw.seed), draw.reference.c_str(),
               reference_applied ? "true" : "false");
  write_scenario_json(f, spec);
  std::fputs(",\n     \"command_lines\": {", f);
  for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
    std::fprintf(f, "%s\n       \"%s\": ", k ? "," : "", config_name(r.spec, k));
    put_string(f, reproducing_command_line(r.spec, draw, r.spec.configs[k]).c_str());
  }
  std::fputs("},\n     \"results\": [", f);
  bool first = true;
  for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) {
    for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
      const std::optional<FlightOutcome>& o = r.flights[r.slot(d, c, k)];
      if (!o) continue;
      if (!first) std::fputc(',', f);
      first = false;
      put_flight(f, r.spec, c, k, *o);
    }
  }
  std::fputs("]}", f);
}

void put_csv_number(std::FILE* f, double v) {
  if (std::isfinite(v)) std::fprintf(f, "%.9g", v);
  std::fputc(',', f);
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

bool write_summary_json(const std::string& path, const CampaignResults& r) {
  const File file = open_for_writing(path);
  if (!file) return false;
  std::FILE* f = file.get();
  put_header(f, r.spec);
  put_statistics(f, r);
  std::fputs("  \"draws\": [\n", f);
  for (std::size_t d = 0; d < r.draws.size(); ++d) {
    put_draw(f, r, d);
    std::fputs(d + 1 < r.draws.size() ? ",\n" : "\n", f);
  }
  std::fputs("  ]\n}\n", f);
  return std::ferror(f) == 0;
}

bool write_flights_csv(const std::string& path, const CampaignResults& r) {
  const File file = open_for_writing(path);
  if (!file) return false;
  std::FILE* f = file.get();
  std::fputs("draw,seed,reference,controller,config,motor_lag_ms,mass_scale,inertia_scale_x,inertia_scale_y,"
             "inertia_scale_z,lift_coeff_scale,lift_decay_per_s,disturbance_frequency_scale,"
             "disturbance_amplitude_scale,wind_N,gust_rms_N,wind_step_time_s,wind_step_N,initial_offset_m,"
             "window_err_m,final_window_err_m,envelope_violations,finite,tumbled,first_tumble_s,max_true_tilt_deg,"
             "fixed_overflow_count\n",
             f);
  for (std::size_t d = 0; d < r.draws.size(); ++d) {
    const Draw& draw = r.draws[d];
    const VehicleScenario& s = draw.scenario;
    for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) {
      for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
        const std::optional<FlightOutcome>& o = r.flights[r.slot(d, c, k)];
        if (!o) continue;
        std::fprintf(f, "%zu,%llu,%s,%s,%s,", d, static_cast<unsigned long long>(draw.seed), draw.reference.c_str(),
                     controller_name(r.spec, c), config_name(r.spec, k));
        for (double v : {s.rotor_time_constant_s * 1e3, s.scales.mass, s.scales.inertia[0], s.scales.inertia[1],
                         s.scales.inertia[2], s.scales.lift_coeff, s.lift_decay_per_s,
                         s.disturbances.force_frequency_scale, s.disturbances.force_scale, norm(s.wind.constant_N),
                         s.wind.gust_rms_N, s.wind.step_time_s, norm(s.wind.step_N), norm(s.initial_offset_m)}) {
          put_csv_number(f, v);
        }
        put_csv_number(f, o->window_err_m ? max_over_axes(*o->window_err_m) : kNoValue);
        put_csv_number(f, o->final_window_err_m ? max_over_axes(*o->final_window_err_m) : kNoValue);
        std::fprintf(f, "%llu,%d,%d,", static_cast<unsigned long long>(o->envelope_violations), o->finite ? 1 : 0,
                     o->tumbled ? 1 : 0);
        put_csv_number(f, o->first_tumble_s.value_or(kNoValue));
        if (std::isfinite(o->max_true_tilt_deg)) std::fprintf(f, "%.9g", o->max_true_tilt_deg);
        // "-": the build has no overflow counter (float, double), not an unknown count.
        if (o->fixed_overflow_count) {
          std::fprintf(f, ",%u\n", *o->fixed_overflow_count);
        } else {
          std::fputs(",-\n", f);
        }
      }
    }
  }
  return std::ferror(f) == 0;
}

bool write_timing_json(const std::string& path, const CampaignSpec& spec, const CampaignTiming& t) {
  const File file = open_for_writing(path);
  if (!file) return false;
  const double per_flight_s = t.flights == 0 ? 0.0 : t.flight_wall_sum_s / static_cast<double>(t.flights);
  std::fprintf(file.get(),
               "{\"runs\": %zu, \"shard\": \"%d/%d\", \"flights\": %zu, \"jobs\": %u, \"duration_s\": %.9g, "
               "\"wall_s\": %.3f, \"flight_wall_mean_s\": %.4f, \"flights_per_s\": %.3f}\n",
               spec.runs, spec.shard.index, spec.shard.count, t.flights, t.jobs, spec.duration_s, t.wall_s,
               per_flight_s, t.wall_s > 0.0 ? static_cast<double>(t.flights) / t.wall_s : 0.0);
  return std::ferror(file.get()) == 0;
}

void print_statistics_table(const CampaignResults& r) {
  std::printf("%-13s %-16s %5s %7s %6s %8s %9s %9s %9s %9s %9s %8s %9s\n", "controller", "config", "runs", "tumbles",
              "nonfin", "env_held", "win_p50", "win_p95", "win_max", "fin_p50", "fin_p95", "tilt_max", "overflows");
  // A statistic over no run (no run flew the window) prints as "-", not as a number.
  struct Cell {
    char text[16];
  };
  auto cell = [](std::optional<double> v) {
    Cell c{};
    if (v) {
      std::snprintf(c.text, sizeof c.text, "%.3g", *v);
    } else {
      std::snprintf(c.text, sizeof c.text, "-");
    }
    return c;
  };
  auto mm = [&cell](const std::optional<Quantiles>& q, double Quantiles::*field) {
    return cell(q ? std::optional<double>(q.value().*field * 1e3) : std::nullopt);
  };
  for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) {
    for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
      const ControllerStatistics s = statistics_for(r, c, k);
      Cell overflows{};
      if (s.fixed_overflows) {
        std::snprintf(overflows.text, sizeof overflows.text, "%llu", static_cast<unsigned long long>(*s.fixed_overflows));
      } else {
        std::snprintf(overflows.text, sizeof overflows.text, "-");
      }
      std::printf("%-13s %-16s %5zu %7zu %6zu %8zu %9s %9s %9s %9s %9s %8s %9s\n", controller_name(r.spec, c),
                  config_name(r.spec, k), s.runs, s.tumbles, s.non_finite, s.envelope_held,
                  mm(s.window_err_m, &Quantiles::p50).text, mm(s.window_err_m, &Quantiles::p95).text,
                  mm(s.window_err_m, &Quantiles::max).text, mm(s.final_window_err_m, &Quantiles::p50).text,
                  mm(s.final_window_err_m, &Quantiles::p95).text,
                  cell(s.max_true_tilt_deg ? std::optional<double>(s.max_true_tilt_deg->max) : std::nullopt).text,
                  overflows.text);
    }
  }
  std::printf("(errors in mm: max over axes of max |e|; win = 18-22 s, fin = last 10 s; tilt in deg;\n"
              " overflows: saturations of the Q31.32 scalar summed over the runs, '-' for float and double)\n");
}

}  // namespace sil::campaign
