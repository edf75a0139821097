#include "sil/campaign/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "sil/campaign/flight_executor.hpp"
#include "sil/campaign/json_output.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "sil/plant/sensor_model.hpp"

namespace sil::campaign {
namespace {

/// A step's value inside the factor's range (a little slack for the sum of the steps).
bool within(const SweepFactor& f, double v) { return v >= f.low_limit - 1e-9 && v <= f.high_limit + 1e-9; }

/// False when the factor's option refuses the value (a step outside the option's range):
/// the walk ends there rather than fly the base vehicle under the step's name.
bool step_spec(const CampaignSpec& campaign, const SweepFactor& factor, const SweepWalk& w, double value,
               FlightSpec& spec) {
  spec = sweep_base_spec(campaign, campaign.controllers[w.controller], campaign.configs[w.config]);
  if (factor.apply(spec, value)) return true;
  std::fprintf(stderr, "sweep: %s = %g refused by its option; the walk ends there\n", factor.name, value);
  return false;
}

}  // namespace

FlightSpec sweep_base_spec(const CampaignSpec& campaign, fc::PositionLawKind controller, ControllerProfile config) {
  Draw base;
  base.seed = campaign.seed;
  if (campaign.profile == DrawProfile::kRealistic) {
    base.scenario.sensors = SensorProfile::mocap();
    base.scenario.rotor_time_constant_s = kTypicalRotorTimeConstant_s;
  }
  base.scenario.seed = campaign.seed;
  return flight_spec_for(campaign, base, controller, config);
}

SweepResult run_sweep(const CampaignSpec& campaign, const SweepFactor& factor, unsigned jobs) {
  SweepResult result;
  result.factor = &factor;
  result.nominal = factor.nominal(sweep_base_spec(campaign, campaign.controllers.front(), campaign.configs.front()));
  for (int direction : {1, -1}) {
    if (direction < 0 && !factor.both_directions) continue;
    for (std::size_t c = 0; c < campaign.controllers.size(); ++c) {
      for (std::size_t k = 0; k < campaign.configs.size(); ++k) result.walks.push_back({c, k, direction, {}, {}, {}, false});
    }
  }
  // Every walk still going flies its next step; the steps of one round fly in parallel.
  for (int n = 0;; ++n) {
    std::vector<std::size_t> active;
    std::vector<FlightSpec> specs;
    for (std::size_t w = 0; w < result.walks.size(); ++w) {
      const SweepWalk& walk = result.walks[w];
      const double value = sweep_value(factor, result.nominal, walk.direction, n);
      FlightSpec spec;
      if (walk.tumbles_at || walk.ended || !within(factor, value)) continue;
      if (!step_spec(campaign, factor, walk, value, spec)) {
        result.walks[w].ended = true;
        continue;
      }
      active.push_back(w);
      specs.push_back(spec);
    }
    if (active.empty()) break;
    const std::string label = std::string(factor.name) + " step " + std::to_string(n);
    const std::vector<RunSummary> flown = fly_all(specs, jobs, label);
    for (std::size_t i = 0; i < active.size(); ++i) {
      SweepWalk& walk = result.walks[active[i]];
      const double value = sweep_value(factor, result.nominal, walk.direction, n);
      const FlightOutcome o = outcome_of(flown[i]);
      walk.steps.push_back({value, o});
      if (!walk.breaks_at && (o.envelope_violations > 0 || !o.finite)) walk.breaks_at = value;
      if (!walk.tumbles_at && (o.tumbled || !o.finite)) walk.tumbles_at = value;
    }
  }
  return result;
}

bool write_sweep_json(const std::string& path, const CampaignSpec& campaign, const SweepResult& r) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!file) return false;
  std::FILE* f = file.get();
  const SweepFactor& factor = *r.factor;
  std::fprintf(f, "{\n  \"schema\": \"ppcfc-campaign-sweep/1\",\n  \"factor\": \"%s\",\n  \"unit\": \"%s\",\n"
               "  \"profile\": \"%s\",\n  \"seed\": %llu,\n  \"precision\": \"%s\",\n  \"state_source\": \"%s\",\n  \"duration_s\": %.9g,\n"
               "  \"nominal\": %.9g,\n  \"step\": %.9g,\n  \"geometric\": %s,\n  \"limits\": [%.9g, %.9g],\n"
               "  \"walks\": [",
               factor.name, factor.unit, draw_profile_name(campaign.profile),
               static_cast<unsigned long long>(campaign.seed), precision_name(campaign.precision),
               state_source_name(campaign.state_source), campaign.duration_s,
               r.nominal, factor.step, factor.geometric ? "true" : "false", factor.low_limit, factor.high_limit);
  for (std::size_t w = 0; w < r.walks.size(); ++w) {
    const SweepWalk& walk = r.walks[w];
    const ControllerProfile config = campaign.configs[walk.config];
    FlightSpec base = sweep_base_spec(campaign, campaign.controllers[walk.controller], config);
    std::fprintf(f, "%s\n    {\"controller\": \"%s\", \"config\": \"%s\", \"direction\": \"%s\", \"breaks_at\": ",
                 w ? "," : "", fc::position_law_name(campaign.controllers[walk.controller]).data(),
                 profile_name(config), walk.direction > 0 ? "up" : "down");
    put_optional(f, walk.breaks_at);
    std::fputs(", \"tumbles_at\": ", f);
    put_optional(f, walk.tumbles_at);
    std::fputs(",\n     \"base_command_line\": ", f);
    put_string(f, scenario_command_line(base).c_str());
    std::fputs(",\n     \"steps\": [", f);
    for (std::size_t i = 0; i < walk.steps.size(); ++i) {
      const SweepStep& s = walk.steps[i];
      std::fprintf(f, "%s\n       {\"value\": %.9g, \"envelope_violations\": %llu, \"tumbled\": %s, \"finite\": %s, "
                   "\"window_err_m\": ",
                   i ? "," : "", s.value, static_cast<unsigned long long>(s.outcome.envelope_violations),
                   s.outcome.tumbled ? "true" : "false", s.outcome.finite ? "true" : "false");
      put_triple(f, s.outcome.window_err_m);
      std::fputs(", \"final_window_err_m\": ", f);
      put_triple(f, s.outcome.final_window_err_m);
      std::fputs(", \"max_true_tilt_deg\": ", f);
      put_number(f, s.outcome.max_true_tilt_deg);
      std::fputs("}", f);
    }
    std::fputs("]}", f);
  }
  std::fputs("\n  ]\n}\n", f);
  return std::ferror(f) == 0;
}

void print_sweep_table(const CampaignSpec& campaign, const SweepResult& r) {
  const SweepFactor& factor = *r.factor;
  std::printf("sweep %s (%s), nominal %.6g, %s %.6g per step, limits [%.6g, %.6g]\n", factor.name,
              factor.unit[0] ? factor.unit : "-", r.nominal, factor.geometric ? "x" : "+", factor.step,
              factor.low_limit, factor.high_limit);
  std::printf("  %-13s %-7s %-5s %14s %14s\n", "controller", "config", "dir", "envelope breaks", "tumbles");
  for (const SweepWalk& w : r.walks) {
    char breaks[32] = "not in range";
    char tumbles[32] = "not in range";
    if (w.breaks_at) std::snprintf(breaks, sizeof breaks, "%.6g", *w.breaks_at);
    if (w.tumbles_at) std::snprintf(tumbles, sizeof tumbles, "%.6g", *w.tumbles_at);
    std::printf("  %-13s %-7s %-5s %14s %14s\n", fc::position_law_name(campaign.controllers[w.controller]).data(),
                profile_name(campaign.configs[w.config]), w.direction > 0 ? "up" : "down", breaks, tumbles);
  }
}

}  // namespace sil::campaign
