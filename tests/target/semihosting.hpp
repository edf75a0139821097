// ARM semihosting (the "Angel" interface, bkpt 0xAB on M-profile): console output and exit
// status for the emulated images under qemu-system-arm -semihosting-config enable=on.
// Never linked into the flight image: a bkpt without a debugger attached would fault.
#pragma once

#include <cstdint>

namespace fc::target {

/// Writes a NUL-terminated string to the host's console (SYS_WRITE0).
void semihosting_write(const char* text);
/// Opens a host file for binary reading (SYS_OPEN, mode "rb"; the path is relative to
/// QEMU's working directory). Returns the handle, or -1.
int semihosting_open_read(const char* path);
/// Reads exactly `bytes` bytes (SYS_READ); false on a short read or an error.
bool semihosting_read(int handle, void* buffer, std::uint32_t bytes);
void semihosting_close(int handle);
/// Ends the emulation; QEMU exits with status 0 for success, 1 otherwise (SYS_EXIT).
[[noreturn]] void semihosting_exit(bool success);

/// A fixed-capacity line buffer for "key value" output without stdio (newlib's printf
/// would pull in malloc).
class Line {
 public:
  Line& text(const char* s);
  Line& u64(std::uint64_t v);
  Line& i64(std::int64_t v);
  /// 16 hex digits.
  Line& hex64(std::uint64_t v);
  /// The IEEE-754 bit pattern in hex: exact, and trivially parsed on the host.
  Line& f64_bits(double v);
  void emit();  ///< appends '\n', writes, clears

 private:
  void put(char c);
  char buffer_[240] = {};
  unsigned length_ = 0;
};

}  // namespace fc::target
