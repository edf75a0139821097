// The bit-exactness test's host side (tools/target): the Q31.32 core of the host build flies
// the paper's helix against the plant, exactly as the FPU-less image emulated_fixed_flight
// does on the Cortex-M3 (the same configuration, reference and state conversion from
// tests/target/m3_flight_setup.hpp), and records for every one of the 30 000 ticks the
// state it was fed and the rotor command it produced. It then replays the file through a
// fresh controller (the host fed the recorded sequence, as the target will be) and prints
// the hash of that replay's commands; emulated_fixed_replay must print the same hash.
//
//   fixed_replay_record OUT_DIR   writes OUT_DIR/fixed_replay_{paper,flight}.bin
// Exit 0 on success; 1 if the replay differs from the recording or a state conversion
// differs from fixed_point_host.hpp's (the conversion the host experiment uses).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/flight_controller.hpp"
#include "firmware/math/fixed_point_host.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "tests/target/m3_flight_setup.hpp"

namespace {

using fc::Q32;
using fc::target::M3Profile;
constexpr std::uint32_t kTicks = 30000;

bool conversion_agrees(double v) {
  return fc::target::q32_from_double_bits(v) == fc::math::from_double_host<std::int64_t, 32>(v);
}

bool record(M3Profile profile, const std::string& path) {
  auto controller = std::make_unique<fc::FlightController<Q32>>();
  if (controller->configure(fc::target::m3_config<Q32>(profile)) != fc::FlightController<Q32>::ConfigureResult::kOk) {
    std::fprintf(stderr, "configuration rejected\n");
    return false;
  }
  fc::math::reset_fixed_overflow_count();
  sil::QuadrotorPlant plant(sil::PlantParams::paper_perturbed(), sil::DisturbanceConfig{});
  plant.reset(sil::QuadrotorPlant::paper_initial_state());
  std::vector<fc::target::ReplayRecord> records(kTicks);
  std::uint64_t conversion_mismatches = 0;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    const fc::VehicleState<double> truth = plant.state();
    for (std::size_t i = 0; i < 3; ++i) {
      for (const double v : {truth.position_m[i], truth.velocity_m_s[i], truth.euler_rad[i], truth.body_rate_rad_s[i]}) {
        conversion_mismatches += conversion_agrees(v) ? 0U : 1U;
      }
    }
    const fc::VehicleState<Q32> measured = fc::target::state_from_plant<Q32>(truth);
    const fc::RotorCommand<Q32> cmd = controller->tick(measured, fc::target::m3_reference<Q32>(k));
    fc::target::pack_state(measured, records[k]);
    fc::RotorCommand<double> applied;
    for (std::size_t r = 0; r < 4; ++r) {
      records[k].command_raw[r] = cmd.rotor_speed_rad_s[r].raw();
      applied.rotor_speed_rad_s[r] = fc::target::to_plant(cmd.rotor_speed_rad_s[r]);
    }
    plant.set_rotor_speeds(applied);
    plant.advance(1e-3);
  }
  const std::uint32_t flight_overflows = fc::math::fixed_overflow_count();

  fc::target::ReplayHeader header;
  header.profile = static_cast<std::uint32_t>(profile);
  header.ticks = kTicks;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(&header, sizeof header, 1, f) != 1 ||
      std::fwrite(records.data(), sizeof(fc::target::ReplayRecord), records.size(), f) != records.size() ||
      std::fclose(f) != 0) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return false;
  }

  // The replay: read back, fresh controller, the recorded states only.
  std::vector<fc::target::ReplayRecord> read(kTicks);
  fc::target::ReplayHeader read_header;
  f = std::fopen(path.c_str(), "rb");
  if (f == nullptr || std::fread(&read_header, sizeof read_header, 1, f) != 1 ||
      std::fread(read.data(), sizeof(fc::target::ReplayRecord), read.size(), f) != read.size()) {
    std::fprintf(stderr, "cannot read back %s\n", path.c_str());
    if (f != nullptr) std::fclose(f);
    return false;
  }
  std::fclose(f);
  controller = std::make_unique<fc::FlightController<Q32>>();
  controller->configure(fc::target::m3_config<Q32>(profile));
  fc::target::CommandHash hash;
  std::uint64_t replay_mismatches = 0;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    const fc::RotorCommand<Q32> cmd =
        controller->tick(fc::target::unpack_state(read[k]), fc::target::m3_reference<Q32>(k));
    hash.add(cmd);
    for (std::size_t r = 0; r < 4; ++r) replay_mismatches += cmd.rotor_speed_rad_s[r].raw() == read[k].command_raw[r] ? 0U : 1U;
  }
  std::printf("%s host_replay ticks %u hash %016llx mismatches %llu conversion_mismatches %llu fixed_overflow_count %u\n",
              fc::target::profile_name(profile), kTicks, static_cast<unsigned long long>(hash.value),
              static_cast<unsigned long long>(replay_mismatches), static_cast<unsigned long long>(conversion_mismatches),
              flight_overflows);
  return replay_mismatches == 0 && conversion_mismatches == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fixed_replay_record OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  bool ok = record(M3Profile::kPaper, dir + "/fixed_replay_paper.bin");
  ok = record(M3Profile::kFlight, dir + "/fixed_replay_flight.bin") && ok;
  return ok ? 0 : 1;
}
