// Small helpers for the campaign's hand-written JSON: a number that is not finite is
// written as null (JSON has no NaN), an absent optional as null.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

namespace sil::campaign {

inline void put_number(std::FILE* f, double v) {
  if (std::isfinite(v)) {
    std::fprintf(f, "%.9g", v);
  } else {
    std::fputs("null", f);
  }
}

inline void put_optional(std::FILE* f, const std::optional<double>& v) {
  if (v) {
    put_number(f, *v);
  } else {
    std::fputs("null", f);
  }
}

inline void put_triple(std::FILE* f, const std::optional<std::array<double, 3>>& v) {
  if (!v) {
    std::fputs("null", f);
    return;
  }
  std::fputc('[', f);
  for (std::size_t i = 0; i < 3; ++i) {
    if (i > 0) std::fputs(", ", f);
    put_number(f, (*v)[i]);
  }
  std::fputc(']', f);
}

/// A string with JSON's escapes for quotes and backslashes (the campaign writes no
/// control characters).
inline void put_string(std::FILE* f, const char* s) {
  std::fputc('"', f);
  for (; *s != '\0'; ++s) {
    if (*s == '"' || *s == '\\') std::fputc('\\', f);
    std::fputc(*s, f);
  }
  std::fputc('"', f);
}

}  // namespace sil::campaign
