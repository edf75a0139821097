#include "sil/campaign/campaign_options.hpp"

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "hal/linux/command_line.hpp"
#include "sil/campaign/sweep_factors.hpp"

namespace sil::campaign {
namespace {

using fc::hal::linux_host::to_double;
using fc::hal::linux_host::to_long;

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t at = s.find(sep, start);
    const std::size_t end = at == std::string_view::npos ? s.size() : at;
    parts.emplace_back(s.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool parse_controllers(std::string_view v, std::vector<fc::PositionLawKind>& out) {
  out.clear();
  for (const std::string& name : split(v, ',')) {
    const auto* known = std::find_if(fc::kAllPositionLaws.begin(), fc::kAllPositionLaws.end(),
                                     [&name](fc::PositionLawKind c) { return fc::position_law_name(c) == name; });
    if (known == fc::kAllPositionLaws.end() || std::find(out.begin(), out.end(), *known) != out.end()) return false;
    out.push_back(*known);
  }
  return !out.empty();
}

bool parse_configs(std::string_view v, std::vector<ControllerProfile>& out) {
  out.clear();
  for (const std::string& name : split(v, ',')) {
    ControllerProfile p = ControllerProfile::kPaper;
    if (!parse_profile_name(name, p)) return false;
    if (std::find(out.begin(), out.end(), p) != out.end()) return false;
    out.push_back(p);
  }
  return !out.empty();
}

bool parse_shard(std::string_view v, Shard& shard) {
  const std::vector<std::string> parts = split(v, '/');
  long k = 0;
  long n = 0;
  if (parts.size() != 2 || !to_long(parts[1], 1, 1'000'000, n) || !to_long(parts[0], 1, n, k)) return false;
  shard = {static_cast<int>(k), static_cast<int>(n)};
  return true;
}

bool take(CampaignOptions& o, std::string_view name, std::string_view value) {
  CampaignSpec& s = o.spec;
  long n = 0;
  if (name == "--runs") {
    if (!to_long(value, 1, 10'000'000, n)) return false;
    s.runs = static_cast<std::size_t>(n);
  } else if (name == "--seed") {
    if (!to_long(value, 0, 2'000'000'000'000L, n)) return false;
    s.seed = static_cast<std::uint64_t>(n);
  } else if (name == "--profile") {
    if (value != "realistic" && value != "ideal") return false;
    s.profile = value == "ideal" ? DrawProfile::kIdeal : DrawProfile::kRealistic;
  } else if (name == "--controllers") {
    return parse_controllers(value, s.controllers);
  } else if (name == "--configs") {
    return parse_configs(value, s.configs);
  } else if (name == "--precision") {
    if (value != "float" && value != "double" && value != "fixed") return false;
    s.precision = value == "double" ? Precision::kDouble : (value == "fixed" ? Precision::kFixed : Precision::kFloat);
  } else if (name == "--state-source") {
    if (value != "truth" && value != "estimator") return false;
    s.state_source = value == "estimator" ? StateSource::kEstimator : StateSource::kTruth;
  } else if (name == "--schedule") {
    if (value != "position-first" && value != "position-deferred") return false;
    s.position_loop_deferred = value == "position-deferred";
  } else if (name == "--jobs") {
    if (!to_long(value, 1, 1024, n)) return false;
    o.jobs = static_cast<unsigned>(n);
  } else if (name == "--duration") {
    return to_double(value, s.duration_s) && s.duration_s > 0.0 && s.duration_s <= 86400.0;
  } else if (name == "--out") {
    o.out_dir = value;
  } else if (name == "--shard") {
    return parse_shard(value, s.shard);
  } else if (name == "--sweep") {
    o.sweep = value;
    return value == "all" || find_sweep_factor(value) != nullptr;
  } else {
    return false;
  }
  return true;
}

}  // namespace

void print_campaign_usage() {
  std::puts(
      "usage: campaign --runs N --seed S [--profile realistic|ideal]\n"
      "                [--controllers bndic,ndic-eso,ndic-hdo,ppc-ndic-hdo] [--configs paper,flight,flight-decoupled]\n"
      "                [--precision float|double|fixed] [--state-source truth|estimator]\n"
      "                [--schedule position-first|position-deferred]  (the image's order of a position tick)\n"
      "                [--jobs J] [--duration S] [--out DIR]\n"
      "                [--shard K/N]          fly the K-th (1..N) of N disjoint slices: DIR/shard_K_of_N.txt\n"
      "       campaign --merge DIR... [--out DIR]   combine shard files into the unsharded summary\n"
      "       campaign --sweep PARAM|all [--seed S --profile P --controllers .. --configs .. --duration S]\n"
      "  outputs (DIR, default out/campaign): summary.json, flights.csv, timing.json; sweep_<PARAM>.json\n"
      "  draw ranges, statistics and sweep steps: docs/campaign.md. Sweep factors:");
  for (const SweepFactor& f : sweep_factors()) std::printf("    %s\n", f.name);
}

bool parse_campaign_options(int argc, char** argv, CampaignOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view name = argv[i];
    if (name == "--merge") {
      // --merge takes every following argument up to the next option.
      for (; i + 1 < argc && !std::string_view(argv[i + 1]).starts_with("--"); ++i) o.merge_dirs.emplace_back(argv[i + 1]);
      if (o.merge_dirs.empty()) {
        std::fprintf(stderr, "campaign: --merge needs at least one directory\n");
        return false;
      }
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "campaign: %s needs a value\n", argv[i]);
      return false;
    }
    const std::string_view value = argv[++i];
    if (!take(o, name, value)) {
      std::fprintf(stderr, "campaign: unknown option or bad value: %s %s\n", argv[i - 1], argv[i]);
      return false;
    }
  }
  if (o.spec.precision == Precision::kFixed && o.spec.state_source == StateSource::kEstimator) {
    std::fprintf(stderr, "campaign: the estimator has no fixed-point build yet (--precision fixed flies on the sensed truth)\n");
    return false;
  }
  if (!o.merge_dirs.empty() && (!o.spec.shard.whole() || !o.sweep.empty())) {
    std::fprintf(stderr, "campaign: --merge takes neither --shard nor --sweep\n");
    return false;
  }
  return true;
}

}  // namespace sil::campaign
