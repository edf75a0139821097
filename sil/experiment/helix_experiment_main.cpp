// The paper's experiment, in process: every controller x precision x envelope flies the
// 30 s helix from the paper's initial state against the perturbed, disturbed plant.
// Writes <out>/summary.json and one CSV per run, and prints the comparison table.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/app/flight_controller_config.hpp"
#include "hal/linux/command_line.hpp"
#include "sil/experiment/closed_loop_flight.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "sil/experiment/summary_report.hpp"

namespace {

struct Options {
  std::string out_dir = "out/helix";
  std::vector<fc::PositionLawKind> controllers{fc::kAllPositionLaws.begin(), fc::kAllPositionLaws.end()};
  std::vector<sil::Precision> precisions{sil::Precision::kDouble, sil::Precision::kFloat};
  std::vector<sil::EnvelopeChoice> envelopes{sil::EnvelopeChoice::kPaper, sil::EnvelopeChoice::kFeasible};
  std::array<double, 3> feasible_h{};
  double tilt_limit_deg = 45.0;
  double duration_s = 30.0;
  int log_every = 5;
  sil::TorqueDisturbanceReading torque_reading = sil::TorqueDisturbanceReading::kTorque;
  bool through_can_codec = false;
  bool classic_state_codec = false;
  bool position_loop_deferred = false;
  sil::FlightSpec scenario;  ///< --config and the scenario options, copied into every run
};

void usage() {
  std::puts(
      "usage: helix_experiment [--out DIR] [--controllers bndic,ndic-eso,ndic-hdo,ppc-ndic-hdo]\n"
      "                        [--precisions double,float,fixed] [--envelopes paper,feasible]\n"
      "                        [--feasible-h HX,HY,HZ] [--tilt-limit-deg DEG] [--duration S]\n"
      "                        [--log-every TICKS (0 = no CSV)] [--torque-reading torque|angular-acceleration]\n"
      "                        [--through-can-codec]  (state, or RawIMU + MocapPose on the estimate, and commands through the SIL's CAN codecs)\n"
      "                        [--through-classic-can-codec]  (the same with the classic three-frame state)\n"
      "                        [--schedule position-first|position-deferred]  (a position tick's order: tick()'s,\n"
      "                                 or the STM32F405 image's, the new setpoint one tick later)");
  std::fputs(sil::scenario_option_usage(), stdout);
}

std::vector<std::string> split(std::string_view s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? s.size() : comma;
    if (end > start) parts.emplace_back(s.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool parse(int argc, char** argv, Options& o) {
  const auto& h = fc::FlightControllerConfig<double>::kFeasibleDecayRates;
  o.feasible_h = {h[0], h[1], h[2]};
  const fc::hal::linux_host::CommandLine command_line(argc, argv);
  command_line.exit_on_help(usage);
  using fc::hal::linux_host::to_double;
  long n = 0;
  const bool ok = command_line.parse({"--through-can-codec", "--through-classic-can-codec"}, [&](std::string_view a,
                                                                                                  std::string_view v) {
    const sil::OptionResult scenario_option = sil::apply_scenario_option(a, v, o.scenario);
    if (scenario_option != sil::OptionResult::kNotMine) return scenario_option == sil::OptionResult::kTaken;
    if (a == "--through-can-codec" || a == "--through-classic-can-codec") {
      o.through_can_codec = true;
      o.classic_state_codec = a == "--through-classic-can-codec";
    } else if (a == "--schedule") {
      if (v != "position-first" && v != "position-deferred") return false;
      o.position_loop_deferred = v == "position-deferred";
    } else if (a == "--out") {
      o.out_dir = v;
    } else if (a == "--controllers") {
      o.controllers.clear();
      for (const std::string& name : split(v)) {
        bool found = false;
        for (fc::PositionLawKind k : fc::kAllPositionLaws) {
          if (fc::position_law_name(k) == name) {
            o.controllers.push_back(k);
            found = true;
          }
        }
        if (!found) return false;
      }
    } else if (a == "--precisions") {
      o.precisions.clear();
      for (const std::string& p : split(v)) {
        if (p != "double" && p != "float" && p != "fixed") return false;
        o.precisions.push_back(p == "double" ? sil::Precision::kDouble
                                             : (p == "float" ? sil::Precision::kFloat : sil::Precision::kFixed));
      }
    } else if (a == "--envelopes") {
      o.envelopes.clear();
      for (const std::string& e : split(v)) {
        if (e != "paper" && e != "feasible") return false;
        o.envelopes.push_back(e == "paper" ? sil::EnvelopeChoice::kPaper : sil::EnvelopeChoice::kFeasible);
      }
    } else if (a == "--feasible-h") {
      const std::vector<std::string> parts = split(v);
      if (parts.size() != 3) return false;
      for (std::size_t k = 0; k < 3; ++k) {
        if (!to_double(parts[k], o.feasible_h[k]) || o.feasible_h[k] <= 0.0) return false;
      }
    } else if (a == "--tilt-limit-deg") {
      return to_double(v, o.tilt_limit_deg);
    } else if (a == "--duration") {
      return to_double(v, o.duration_s);
    } else if (a == "--log-every") {
      if (!fc::hal::linux_host::to_long(v, 0, 1'000'000, n)) return false;
      o.log_every = static_cast<int>(n);
    } else if (a == "--torque-reading") {
      if (v != "torque" && v != "angular-acceleration") return false;
      o.torque_reading = v == "torque" ? sil::TorqueDisturbanceReading::kTorque
                                       : sil::TorqueDisturbanceReading::kAngularAcceleration;
    } else {
      return false;
    }
    return true;
  });
  return ok && o.duration_s > 0.0 && o.duration_s <= 86400.0 && o.tilt_limit_deg > 0.0 && o.tilt_limit_deg < 80.0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    usage();
    return 2;
  }
  const bool any_fixed = std::find(o.precisions.begin(), o.precisions.end(), sil::Precision::kFixed) != o.precisions.end();
  if (any_fixed && o.scenario.state_source == sil::StateSource::kEstimator) {
    // Refused before anything flies: a run that cannot fly has no figures to report.
    std::fprintf(stderr, "helix_experiment: the fixed-point build has no estimator yet "
                         "(--precisions fixed with --state-source estimator)\n");
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const auto& paper_h = fc::FlightControllerConfig<double>::kPaperDecayRates;
  std::vector<sil::RunRecord> runs;
  for (sil::EnvelopeChoice env : o.envelopes) {
    for (sil::Precision precision : o.precisions) {
      for (fc::PositionLawKind controller : o.controllers) {
        sil::RunRecord r;
        r.spec.controller = controller;
        r.spec.precision = precision;
        r.spec.envelope = env;
        r.spec.decay_rates_1_s =
            env == sil::EnvelopeChoice::kPaper ? std::array<double, 3>{paper_h[0], paper_h[1], paper_h[2]} : o.feasible_h;
        r.spec.duration_s = o.duration_s;
        r.spec.tilt_limit_deg = o.tilt_limit_deg;
        r.spec.profile = o.scenario.profile;
        r.spec.reference = o.scenario.reference;
        r.spec.scenario = o.scenario.scenario;
        r.spec.state_source = o.scenario.state_source;
        r.spec.estimator_pose_latency_ms = o.scenario.estimator_pose_latency_ms;
        r.spec.scenario.disturbances.torque_reading = o.torque_reading;
        r.spec.log_every_ticks = o.log_every;
        r.spec.through_can_codec = o.through_can_codec;
        r.spec.classic_state_codec = o.classic_state_codec;
        r.spec.position_loop_deferred = o.position_loop_deferred;
        r.csv_name = std::string(fc::position_law_name(controller)) + "_" + sil::precision_name(precision) + "_" +
                     sil::envelope_name(env) + ".csv";
        if (o.log_every > 0) r.spec.csv_path = o.out_dir + "/" + r.csv_name;
        r.summary = sil::fly(r.spec);
        runs.push_back(r);
      }
    }
  }
  const std::string summary_path = o.out_dir + "/summary.json";
  if (!sil::write_summary_json(summary_path, o.duration_s, runs)) {
    std::fprintf(stderr, "cannot write %s\n", summary_path.c_str());
    return 1;
  }
  sil::print_table(runs);
  std::printf("wrote %s\n", summary_path.c_str());
  return 0;
}
