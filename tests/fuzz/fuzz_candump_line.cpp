// canlog_decode's candump-line reader (sil/nodes/candump_line.hpp) on arbitrary lines of
// at most 511 characters (what canlog_decode's fgets buffer hands it).
//
// Invariants for a line it accepts:
//   - the timestamp is finite, in [0, 1e12] s, and its microsecond count fits a uint64_t;
//   - a 3-digit id is an 11-bit frame (id <= 0x7FF), an 8-digit id a 29-bit-format frame;
//   - a classic frame has at most 8 bytes, an FD frame a valid CAN FD length;
//   - round trip: the frame written back in candump's format reads back identically.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "sil/nodes/candump_line.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

std::string format_line(double t_s, const fc::protocol::CanAnyFrame& f, bool remote) {
  char head[64];
  std::snprintf(head, sizeof head, "(%.6f) vcan0 ", t_s);
  char id[16];
  std::snprintf(id, sizeof id, f.extended ? "%08X" : "%03X", static_cast<unsigned>(f.id));
  std::string line = std::string(head) + id + "#";
  if (remote) return line + "R\n";
  if (f.fd) line += std::string("#") + (f.bit_rate_switch ? "1" : "0");
  for (std::size_t i = 0; i < f.length; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    line += b;
  }
  return line + "\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 511) return 0;
  const std::string line(reinterpret_cast<const char*>(data), size);  // c_str() stops at the first NUL, as fgets' reader
  double t_s = -1.0;
  fc::protocol::CanAnyFrame frame;
  bool remote = false;
  if (!sil::parse_candump_line(line.c_str(), t_s, frame, remote)) return 0;

  FUZZ_CHECK(std::isfinite(t_s) && t_s >= 0.0 && t_s <= sil::kCandumpMaxTimestampS);
  FUZZ_CHECK(t_s * 1e6 < 18446744073709551615.0);  // canlog_decode's static_cast<uint64_t>(t * 1e6) is defined
  if (!frame.extended) FUZZ_CHECK(frame.id <= 0x7FFU);
  if (remote) return 0;
  if (frame.fd) {
    FUZZ_CHECK(fc::protocol::is_valid_fd_length(frame.length));
  } else {
    FUZZ_CHECK(frame.length <= 8);
  }

  // Round trip through candump's own format. The timestamp is printed to the microsecond
  // (candump's resolution), so it is compared to that resolution.
  const std::string again = format_line(t_s, frame, remote);
  double t2 = -1.0;
  fc::protocol::CanAnyFrame frame2;
  bool remote2 = true;
  FUZZ_CHECK(sil::parse_candump_line(again.c_str(), t2, frame2, remote2));
  FUZZ_CHECK(!remote2);
  FUZZ_CHECK(std::fabs(t2 - t_s) <= 1e-6 + 1e-15 * t_s);
  FUZZ_CHECK(frame2.id == frame.id && frame2.extended == frame.extended && frame2.fd == frame.fd);
  FUZZ_CHECK(frame2.length == frame.length);
  FUZZ_CHECK(!frame.fd || frame2.bit_rate_switch == frame.bit_rate_switch);
  FUZZ_CHECK(std::memcmp(frame.data.data(), frame2.data.data(), frame.length) == 0);
  return 0;
}
