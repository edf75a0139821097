// What every fuzz harness shares: a reader that takes fixed-size fields off libFuzzer's
// byte string (zeros once it runs out, so every input is a complete, deterministic
// scenario), and the check that ends the run on a broken invariant.
//
// FUZZ_CHECK traps (SIGILL, which libFuzzer reports as a crash with the input saved)
// instead of printing: the harnesses assert properties the code documents, and any
// violation is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#define FUZZ_CHECK(cond)                                                              \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "invariant violated: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      __builtin_trap();                                                               \
    }                                                                                 \
  } while (false)

namespace fc::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }

  /// The next sizeof(T) bytes as T (little-endian host), zero-padded at the end.
  template <typename T>
  T take() {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned char bytes[sizeof(T)] = {};
    for (std::size_t i = 0; i < sizeof(T) && pos_ < size_; ++i) bytes[i] = data_[pos_++];
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    return v;
  }

  bool take_bool() { return (take<std::uint8_t>() & 1U) != 0; }

  /// Up to max_len bytes as a string (length byte first).
  std::string take_string(std::size_t max_len) {
    const std::size_t n = take<std::uint8_t>() % (max_len + 1);
    std::string s;
    for (std::size_t i = 0; i < n && pos_ < size_; ++i) s.push_back(static_cast<char>(data_[pos_++]));
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Floats of every class from one byte of choice plus raw bits: raw (any bit pattern,
/// NaNs and denormals included), or one of the values fuzzers rarely hit by chance.
template <typename T>
T take_scalar(FuzzInput& in, T typical_scale) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  const std::uint8_t kind = in.take<std::uint8_t>();
  switch (kind % 8) {
    case 0: {  // raw bit pattern
      const Bits bits = in.take<Bits>();
      T v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    case 1: return static_cast<T>(in.take<std::int16_t>()) * typical_scale / T(8192);  // plausible
    case 2: return std::numeric_limits<T>::max() * ((kind & 0x80U) != 0 ? T(-1) : T(1));
    case 3: return std::numeric_limits<T>::denorm_min() * static_cast<T>(in.take<std::uint8_t>());
    case 4: return std::numeric_limits<T>::infinity() * ((kind & 0x80U) != 0 ? T(-1) : T(1));
    case 5: return std::numeric_limits<T>::quiet_NaN();
    case 6: return static_cast<T>(in.take<std::int32_t>()) * T(1e-3);  // large but finite
    default: return static_cast<T>(in.take<std::int8_t>()) * typical_scale / T(128);
  }
}

}  // namespace fc::fuzz
