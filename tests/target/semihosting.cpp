#include "tests/target/semihosting.hpp"

#include <cstring>

namespace fc::target {
namespace {
constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysClose = 0x02;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysRead = 0x06;
constexpr std::uint32_t kOpenModeReadBinary = 1;  // fopen mode "rb"
std::uint32_t string_length(const char* s) {
  std::uint32_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;

std::uint32_t call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace

void semihosting_write(const char* text) { call(kSysWrite0, text); }

int semihosting_open_read(const char* path) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(path)),
                                  kOpenModeReadBinary, string_length(path)};
  return static_cast<int>(call(kSysOpen, block));
}

bool semihosting_read(int handle, void* buffer, std::uint32_t bytes) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buffer)), bytes};
  return call(kSysRead, block) == 0U;  // r0 = the number of bytes NOT read
}

void semihosting_close(int handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  call(kSysClose, block);
}

void semihosting_exit(bool success) {
  // On AArch32 SYS_EXIT takes the reason code itself in r1, not a parameter block.
  call(kSysExit, reinterpret_cast<const void*>(success ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown));
  for (;;) {
  }
}

void Line::put(char c) {
  if (length_ + 2 < sizeof buffer_) buffer_[length_++] = c;
}

Line& Line::text(const char* s) {
  while (*s != '\0') put(*s++);
  return *this;
}

Line& Line::u64(std::uint64_t v) {
  char digits[21];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10U);
    v /= 10U;
  } while (v != 0U);
  while (n > 0) put(digits[--n]);
  return *this;
}

Line& Line::i64(std::int64_t v) {
  if (v < 0) {
    put('-');
    return u64(static_cast<std::uint64_t>(-(v + 1)) + 1U);
  }
  return u64(static_cast<std::uint64_t>(v));
}

Line& Line::f64_bits(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return hex64(bits);
}

Line& Line::hex64(std::uint64_t v) {
  static constexpr char kHex[] = "0123456789abcdef";
  for (int shift = 60; shift >= 0; shift -= 4) put(kHex[(v >> shift) & 0xFU]);
  return *this;
}

void Line::emit() {
  buffer_[length_++] = '\n';
  buffer_[length_] = '\0';
  semihosting_write(buffer_);
  length_ = 0;
}

}  // namespace fc::target
