// The bit-exactness test's target side: the Q31.32 core, compiled for the FPU-less
// Cortex-M3 exactly as in emulated_fixed_flight, is fed the states of a flight recorded on
// the host (tests/target/fixed_replay_record.cpp, one file per configuration, read through
// semihosting) and computes its own rotor command for every tick. It prints the FNV-1a
// hash of all its commands (tools/target compares it with the host's) and the first tick,
// if any, at which its command differs from the host's command recorded beside the state.
#include <cstdint>

#include "firmware/app/flight_controller.hpp"
#include "hal/stm32f405/startup.hpp"
#include "tests/target/instruction_counter.hpp"
#include "tests/target/m3_flight_setup.hpp"
#include "tests/target/semihosting.hpp"

extern template class fc::FlightController<fc::Q32>;

namespace {

using fc::target::Line;
using fc::target::M3Profile;

constexpr std::uint32_t kChunkRecords = 64;

fc::FlightController<fc::Q32> g_controller;
fc::target::ReplayRecord g_chunk[kChunkRecords];

bool replay(const char* path, M3Profile profile) {
  const char* name = fc::target::profile_name(profile);
  const int handle = fc::target::semihosting_open_read(path);
  if (handle < 0) {
    Line().text(name).text(" replay_error cannot_open ").text(path).emit();
    return false;
  }
  fc::target::ReplayHeader header;
  if (!fc::target::semihosting_read(handle, &header, sizeof header) || header.magic != fc::target::kReplayMagic ||
      header.version != fc::target::kReplayVersion || header.profile != static_cast<std::uint32_t>(profile)) {
    Line().text(name).text(" replay_error bad_header").emit();
    fc::target::semihosting_close(handle);
    return false;
  }
  if (g_controller.configure(fc::target::m3_config<fc::Q32>(profile)) !=
      fc::FlightController<fc::Q32>::ConfigureResult::kOk) {
    return false;
  }
  fc::math::reset_fixed_overflow_count();
  fc::target::CommandHash hash;
  std::uint64_t mismatches = 0;
  std::uint64_t first_diff = 0;
  std::uint32_t insn_max = 0;
  const std::uint32_t overhead = fc::target::InstructionCounter::overhead();
  bool read_ok = true;
  for (std::uint32_t k0 = 0; k0 < header.ticks && read_ok; k0 += kChunkRecords) {
    const std::uint32_t n = header.ticks - k0 < kChunkRecords ? header.ticks - k0 : kChunkRecords;
    read_ok = fc::target::semihosting_read(handle, g_chunk, n * sizeof(fc::target::ReplayRecord));
    for (std::uint32_t i = 0; i < n && read_ok; ++i) {
      const std::uint64_t k = k0 + i;
      const fc::VehicleState<fc::Q32> state = fc::target::unpack_state(g_chunk[i]);
      const fc::PositionReference<fc::Q32> ref = fc::target::m3_reference<fc::Q32>(k);
      const std::uint32_t t0 = fc::target::InstructionCounter::now();
      const fc::RotorCommand<fc::Q32> cmd = g_controller.tick(state, ref);
      const std::uint32_t insn = fc::target::InstructionCounter::now() - t0 - overhead;
      insn_max = insn > insn_max ? insn : insn_max;
      hash.add(cmd);
      bool same = true;
      for (std::size_t r = 0; r < 4; ++r) same = same && cmd.rotor_speed_rad_s[r].raw() == g_chunk[i].command_raw[r];
      if (!same) {
        if (mismatches == 0) {
          first_diff = k;
          Line line;
          line.text(name).text(" replay_first_diff ").u64(k);
          for (std::size_t r = 0; r < 4; ++r) line.text(" ").i64(cmd.rotor_speed_rad_s[r].raw());
          for (std::size_t r = 0; r < 4; ++r) line.text(" ").i64(g_chunk[i].command_raw[r]);
          line.emit();
        }
        ++mismatches;
      }
    }
  }
  fc::target::semihosting_close(handle);
  if (!read_ok) {
    Line().text(name).text(" replay_error short_read").emit();
    return false;
  }
  Line line;
  line.text(name).text(" replay ticks ").u64(header.ticks).text(" hash ").hex64(hash.value).text(" mismatches ").u64(mismatches);
  line.text(" first_diff ");
  if (mismatches == 0) {
    line.text("none");
  } else {
    line.u64(first_diff);
  }
  line.text(" insn_tick_max ").u64(insn_max).text(" fixed_overflow_count ").u64(fc::math::fixed_overflow_count());
  line.emit();
  return mismatches == 0;
}

}  // namespace

[[noreturn]] void fc::hal::image_main() {
  fc::target::InstructionCounter::start();
  bool ok = replay("fixed_replay_paper.bin", M3Profile::kPaper);
  ok = replay("fixed_replay_flight.bin", M3Profile::kFlight) && ok;
  Line().text("done ").u64(ok ? 1U : 0U).emit();
  fc::target::semihosting_exit(ok);
}
