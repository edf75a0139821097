// The Monte Carlo campaign: N seeded draws of the vehicle, its sensing, wind and initial
// state, flown by every controller in every configuration; or one shard of them; or the
// merge of shards; or one-factor sweeps to the breaking point. docs/campaign.md.
#include <cstdio>
#include <filesystem>
#include <string>

#include "sil/campaign/campaign_options.hpp"
#include "sil/campaign/campaign_report.hpp"
#include "sil/campaign/campaign_runner.hpp"
#include "sil/campaign/flight_executor.hpp"
#include "sil/campaign/shard_file.hpp"
#include "sil/campaign/sweep.hpp"

namespace {

using namespace sil::campaign;

int fail(const std::string& message) {
  std::fprintf(stderr, "campaign: %s\n", message.c_str());
  return 1;
}

int write_full(const CampaignResults& r, const std::string& out) {
  if (!write_summary_json(out + "/summary.json", r)) return fail("cannot write " + out + "/summary.json");
  if (!write_flights_csv(out + "/flights.csv", r)) return fail("cannot write " + out + "/flights.csv");
  print_statistics_table(r);
  std::printf("wrote %s/summary.json and %s/flights.csv\n", out.c_str(), out.c_str());
  return 0;
}

int run_sweeps(const CampaignOptions& o, unsigned jobs) {
  for (const SweepFactor& factor : sweep_factors()) {
    if (o.sweep != "all" && o.sweep != factor.name) continue;
    const SweepResult result = run_sweep(o.spec, factor, jobs);
    const std::string path = o.out_dir + "/sweep_" + factor.name + ".json";
    if (!write_sweep_json(path, o.spec, result)) return fail("cannot write " + path);
    print_sweep_table(o.spec, result);
    std::printf("wrote %s\n", path.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      print_campaign_usage();
      return 0;
    }
  }
  CampaignOptions o;
  if (!parse_campaign_options(argc, argv, o)) {
    print_campaign_usage();
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) return fail("cannot create " + o.out_dir + ": " + ec.message());
  const unsigned jobs = o.jobs > 0 ? o.jobs : default_job_count();

  if (!o.merge_dirs.empty()) {
    CampaignResults merged;
    std::string error;
    if (!merge_shard_directories(o.merge_dirs, merged, error)) return fail(error);
    return write_full(merged, o.out_dir);
  }
  if (!o.sweep.empty()) return run_sweeps(o, jobs);

  CampaignTiming timing;
  const CampaignResults results = fly_campaign(o.spec, jobs, timing);
  const std::string timing_name = o.spec.shard.whole() ? "/timing.json" : "/timing_" +
      std::to_string(o.spec.shard.index) + "_of_" + std::to_string(o.spec.shard.count) + ".json";
  if (!write_timing_json(o.out_dir + timing_name, o.spec, timing)) return fail("cannot write timing");
  std::fprintf(stderr, "%zu flights in %.1f s on %u jobs\n", timing.flights, timing.wall_s, jobs);
  if (!o.spec.shard.whole()) {
    const std::string path = o.out_dir + "/" + shard_file_name(o.spec.shard);
    if (!write_shard_file(path, results)) return fail("cannot write " + path);
    std::printf("wrote %s\n", path.c_str());
    return 0;
  }
  return write_full(results, o.out_dir);
}
