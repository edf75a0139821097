#include "sil/campaign/shard_file.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hal/linux/command_line.hpp"

namespace sil::campaign {
namespace {

constexpr const char* kMagic = "ppcfc-campaign-shard/2";  // 2: the schedule line

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

bool read_double(const std::string& token, double& out) {
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

std::string joined_controllers(const CampaignSpec& s) {
  std::string out;
  for (fc::PositionLawKind c : s.controllers) {
    if (!out.empty()) out += ',';
    out += fc::position_law_name(c);
  }
  return out;
}

std::string joined_configs(const CampaignSpec& s) {
  std::string out;
  for (ControllerProfile k : s.configs) {
    if (!out.empty()) out += ',';
    out += profile_name(k);
  }
  return out;
}

/// The lines that define the campaign (everything but the shard), as written.
std::string definition(const CampaignSpec& s) {
  std::ostringstream o;
  o << "seed " << s.seed << "\nruns " << s.runs << "\nprofile " << draw_profile_name(s.profile) << "\nprecision "
    << precision_name(s.precision) << "\nstate_source " << state_source_name(s.state_source)
    << "\nschedule " << (s.position_loop_deferred ? "position-deferred" : "position-first") << "\nduration_s " << hex(s.duration_s) << "\ncontrollers " << joined_controllers(s)
    << "\nconfigs " << joined_configs(s) << "\n";
  return o.str();
}

void put_optional_triple(std::ostream& o, const std::optional<std::array<double, 3>>& v) {
  for (std::size_t i = 0; i < 3; ++i) o << ' ' << (v ? hex((*v)[i]) : std::string("-"));
}

bool read_optional_triple(std::istream& in, std::optional<std::array<double, 3>>& v) {
  std::array<std::string, 3> t;
  in >> t[0] >> t[1] >> t[2];
  if (t[0] == "-") return t[1] == "-" && t[2] == "-";
  std::array<double, 3> x{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!read_double(t[i], x[i])) return false;
  }
  v = x;
  return true;
}

bool read_flight(std::istream& in, FlightOutcome& o) {
  int finite = 0;
  int tumbled = 0;
  std::string first_tumble;
  std::string tilt;
  in >> finite >> tumbled >> first_tumble >> o.envelope_violations >> tilt;
  o.finite = finite != 0;
  o.tumbled = tumbled != 0;
  if (first_tumble != "-") {
    double t = 0.0;
    if (!read_double(first_tumble, t)) return false;
    o.first_tumble_s = t;
  }
  if (!read_double(tilt, o.max_true_tilt_deg)) return false;
  if (!read_optional_triple(in, o.window_err_m) || !read_optional_triple(in, o.final_window_err_m)) return false;
  LimitCounts& l = o.limit_counts;
  in >> l.tilt_limited >> l.lift_limited >> l.envelope_clamped >> l.mixer_saturated;
  std::string overflows;
  in >> overflows;
  if (overflows != "-") {
    long n = 0;
    if (!fc::hal::linux_host::to_long(overflows, 0, 0xFFFFFFFFL, n)) return false;
    o.fixed_overflow_count = static_cast<std::uint32_t>(n);
  }
  return static_cast<bool>(in);
}

bool parse_definition(std::istream& in, CampaignSpec& s) {
  std::string key;
  std::string profile;
  std::string precision;
  std::string state_source;
  std::string schedule;
  std::string duration;
  std::string controllers;
  std::string configs;
  in >> key >> s.seed >> key >> s.runs >> key >> profile >> key >> precision >> key >> state_source >> key >> schedule >> key >>
      duration >> key >> controllers >> key >> configs;
  if (!in || !read_double(duration, s.duration_s)) return false;
  s.profile = profile == "ideal" ? DrawProfile::kIdeal : DrawProfile::kRealistic;
  if (precision != "double" && precision != "float" && precision != "fixed") return false;
  s.precision = precision == "double" ? Precision::kDouble : (precision == "fixed" ? Precision::kFixed : Precision::kFloat);
  if (state_source != "truth" && state_source != "estimator") return false;
  s.state_source = state_source == "estimator" ? StateSource::kEstimator : StateSource::kTruth;
  if (schedule != "position-first" && schedule != "position-deferred") return false;
  s.position_loop_deferred = schedule == "position-deferred";
  s.controllers.clear();
  std::istringstream cs(controllers);
  for (std::string name; std::getline(cs, name, ',');) {
    const auto* known = std::find_if(fc::kAllPositionLaws.begin(), fc::kAllPositionLaws.end(),
                                     [&name](fc::PositionLawKind c) { return fc::position_law_name(c) == name; });
    if (known == fc::kAllPositionLaws.end()) return false;
    s.controllers.push_back(*known);
  }
  s.configs.clear();
  std::istringstream ks(configs);
  for (std::string name; std::getline(ks, name, ',');) {
    ControllerProfile p = ControllerProfile::kPaper;
    if (!parse_profile_name(name, p)) return false;
    s.configs.push_back(p);
  }
  std::string shard_key;
  in >> shard_key >> s.shard.index >> s.shard.count;
  return in && shard_key == "shard" && !s.controllers.empty() && !s.configs.empty();
}

bool read_shard_file(const std::string& path, CampaignResults& merged, bool first_file, std::string& error) {
  std::ifstream in(path);
  std::string magic;
  std::getline(in, magic);
  CampaignSpec spec;
  if (magic != kMagic || !parse_definition(in, spec)) {
    error = path + ": not a campaign shard file";
    return false;
  }
  if (first_file) {
    CampaignSpec whole = spec;
    whole.shard = Shard{};
    merged = empty_results(whole);
  } else if (definition(spec) != definition(merged.spec)) {
    error = path + ": another campaign than the first shard file's";
    return false;
  }
  std::string key;
  for (in >> key; in && key == "flight"; in >> key) {
    std::size_t d = 0;
    std::size_t c = 0;
    std::size_t k = 0;
    FlightOutcome o;
    in >> d >> c >> k;
    if (!in || d >= spec.runs || c >= spec.controllers.size() || k >= spec.configs.size() || !read_flight(in, o)) {
      error = path + ": malformed flight record";
      return false;
    }
    std::optional<FlightOutcome>& slot = merged.flights[merged.slot(d, c, k)];
    if (slot) {
      error = path + ": flight of draw " + std::to_string(d) + " is in two shard files";
      return false;
    }
    slot = o;
  }
  if (key != "end") {
    error = path + ": truncated (no end line)";
    return false;
  }
  return true;
}

}  // namespace

std::string shard_file_name(const Shard& shard) {
  return "shard_" + std::to_string(shard.index) + "_of_" + std::to_string(shard.count) + ".txt";
}

bool write_shard_file(const std::string& path, const CampaignResults& r) {
  std::ofstream o(path);
  o << kMagic << '\n' << definition(r.spec) << "shard " << r.spec.shard.index << ' ' << r.spec.shard.count << '\n';
  for (std::size_t d = 0; d < r.draws.size(); ++d) {
    for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) {
      for (std::size_t k = 0; k < r.spec.configs.size(); ++k) {
        const std::optional<FlightOutcome>& f = r.flights[r.slot(d, c, k)];
        if (!f) continue;
        o << "flight " << d << ' ' << c << ' ' << k << ' ' << (f->finite ? 1 : 0) << ' ' << (f->tumbled ? 1 : 0) << ' '
          << (f->first_tumble_s ? hex(*f->first_tumble_s) : std::string("-")) << ' ' << f->envelope_violations << ' '
          << hex(f->max_true_tilt_deg);
        put_optional_triple(o, f->window_err_m);
        put_optional_triple(o, f->final_window_err_m);
        const LimitCounts& l = f->limit_counts;
        o << ' ' << l.tilt_limited << ' ' << l.lift_limited << ' ' << l.envelope_clamped << ' ' << l.mixer_saturated
          << ' ' << (f->fixed_overflow_count ? std::to_string(*f->fixed_overflow_count) : std::string("-")) << '\n';
      }
    }
  }
  o << "end\n";
  return static_cast<bool>(o);
}

bool merge_shard_directories(const std::vector<std::string>& directories, CampaignResults& merged,
                             std::string& error) {
  std::vector<std::string> files;
  for (const std::string& dir : directories) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with("shard_") && name.ends_with(".txt")) files.push_back(entry.path().string());
    }
    if (ec) {
      error = dir + ": " + ec.message();
      return false;
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    error = "no shard_*.txt in the merged directories";
    return false;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!read_shard_file(files[i], merged, i == 0, error)) return false;
  }
  std::size_t missing = 0;
  for (const std::optional<FlightOutcome>& f : merged.flights) missing += f ? 0U : 1U;
  if (missing > 0) {
    error = std::to_string(missing) + " flights of the campaign are in no shard file";
    return false;
  }
  return true;
}

}  // namespace sil::campaign
