#include "sil/nodes/candump_line.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace sil {
namespace {
int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parse_candump_line(const char* line, double& t_s, fc::protocol::CanAnyFrame& fr, bool& remote) {
  char iface[64];
  char body[256];
  if (std::sscanf(line, " (%lf) %63s %255s", &t_s, iface, body) != 3) return false;
  // An untrusted timestamp: negative, non-finite or beyond 1e12 s is not a recording's
  // time, and converting it to microseconds would overflow the integer (undefined).
  if (!std::isfinite(t_s) || t_s < 0.0 || t_s > kCandumpMaxTimestampS) return false;
  char* hash = std::strchr(body, '#');
  if (hash == nullptr) return false;
  *hash = '\0';
  const std::size_t id_digits = std::strlen(body);
  if (id_digits != 3 && id_digits != 8) return false;
  for (std::size_t i = 0; i < id_digits; ++i) {
    if (hex(body[i]) < 0) return false;
  }
  fr.id = static_cast<std::uint32_t>(std::strtoul(body, nullptr, 16));
  fr.extended = id_digits == 8;
  // candump writes 3 digits for an 11-bit ID and 8 for a 29-bit one; more bits are no
  // frame's (found by tests/fuzz: "FFF#" used to give a standard frame with ID 0xFFF).
  if (fr.id > (fr.extended ? 0x1FFFFFFFU : 0x7FFU)) return false;
  const char* d = hash + 1;
  remote = *d == 'R';
  if (remote) return true;
  std::size_t max = 8;
  if (*d == '#') {
    const int flags = hex(d[1]);
    if (flags < 0) return false;
    fr.fd = true;
    fr.bit_rate_switch = (flags & 1) != 0;
    max = 64;
    d += 2;
  }
  std::size_t n = 0;
  while (d[0] != '\0' && d[0] != '\n' && d[0] != '_' && n < max) {
    if (d[0] == '.') {
      ++d;
      continue;
    }
    const int hi = hex(d[0]);
    const int lo = d[1] != '\0' ? hex(d[1]) : -1;
    if (hi < 0 || lo < 0) return false;
    fr.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    d += 2;
  }
  fr.length = static_cast<std::uint8_t>(n);
  // More data than the format holds (or a stray digit) is a broken line, not a frame.
  if (d[0] != '\0' && d[0] != '\n' && d[0] != '_') return false;
  return !fr.fd || fc::protocol::is_valid_fd_length(fr.length);
}

}  // namespace sil
