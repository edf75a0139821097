// The parameter registry: the current value of every parameter of kParameterTable, read and
// set by name or by index. A set is refused, and counted per reason, when the parameter is
// unknown, the value's type is not the parameter's, the value is outside [min, max] (or not
// finite), or the vehicle is armed (asked through the is_armed predicate at every set: the
// registry owns no flight state). Checked in that order; a refused set changes nothing.
//
// Cross-parameter rules (the descent lift falling, the descent ramp within its stop time,
// ...) are not checked per set: a user has to change two parameters one after the other.
// They are FlightModeConfig::valid(), which the pre-arm check "parameters-invalid" applies
// to the configuration built from the registry (apply_parameters.hpp).
//
// Values are kept as 32-bit words (float32 bits, int32, 0/1): what the flash store writes.
// Fixed size, no heap, no exceptions. Not for the 1 kHz path: a set walks no more than the
// table (a name look-up compares at most kParameterCount names).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "firmware/parameters/parameter_table.hpp"

namespace fc::params {

/// true while the vehicle is armed (any mode but disarmed). A plain function pointer and a
/// context, so the registry needs no std::function (no heap).
using ArmedPredicate = bool (*)(const void* context);

struct RegistryCounters {
  std::array<std::uint32_t, kSetResultCount> set_results{};  ///< per SetResult (kOk included)
  std::uint32_t load_values_replaced = 0;  ///< values from storage outside their range: default used

  std::uint32_t count(SetResult r) const { return set_results[static_cast<std::size_t>(r)]; }
  std::uint32_t refused() const {
    std::uint32_t n = 0;
    for (std::size_t i = 1; i < kSetResultCount; ++i) n += set_results[i];
    return n;
  }
};

class ParameterRegistry {
 public:
  using Words = std::array<std::uint32_t, kParameterCount>;

  /// `is_armed` may be null: never armed (host tools, tests of the table).
  explicit ParameterRegistry(ArmedPredicate is_armed = nullptr, const void* context = nullptr)
      : is_armed_(is_armed), armed_context_(context) {
    reset_to_defaults();
  }

  static constexpr std::size_t size() { return kParameterCount; }

  static std::optional<std::size_t> find(std::string_view name) {
    for (std::size_t i = 0; i < kParameterCount; ++i) {
      if (kParameterTable[i].name == name) return i;
    }
    return std::nullopt;
  }

  /// The descriptor of `index`, or null when there is none.
  static const ParameterDescriptor* descriptor(std::size_t index) {
    return index < kParameterCount ? &kParameterTable[index] : nullptr;
  }

  /// The current value (index < size(); an index beyond gives a real 0, never UB).
  ParameterValue get(std::size_t index) const {
    if (index >= kParameterCount) return ParameterValue{};
    return from_word(kParameterTable[index].type, words_[index]);
  }
  ParameterValue get(ParameterId id) const { return get(static_cast<std::size_t>(id)); }
  /// The value as a float (real, integer or 0/1).
  float number(ParameterId id) const { return get(id).as_number(); }

  static ParameterValue default_value(std::size_t index) {
    if (index >= kParameterCount) return ParameterValue{};
    return from_number(kParameterTable[index].type, kParameterTable[index].default_value);
  }

  SetResult set(std::size_t index, const ParameterValue& value) {
    const SetResult r = try_set(index, value);
    ++counters_.set_results[static_cast<std::size_t>(r)];
    return r;
  }
  SetResult set(std::string_view name, const ParameterValue& value) {
    const std::optional<std::size_t> index = find(name);
    return set(index ? *index : kParameterCount, value);
  }
  SetResult set(ParameterId id, const ParameterValue& value) { return set(static_cast<std::size_t>(id), value); }

  /// A set whose value has no ParameterType (a DroneCAN string_value): refused as the wrong
  /// type, or as unknown when there is no such parameter; counted like every set.
  SetResult refuse_unrepresentable(std::size_t index) {
    const SetResult r = index < kParameterCount ? SetResult::kWrongType : SetResult::kUnknownParameter;
    ++counters_.set_results[static_cast<std::size_t>(r)];
    return r;
  }

  bool armed() const { return is_armed_ != nullptr && is_armed_(armed_context_); }

  void reset_to_defaults() {
    for (std::size_t i = 0; i < kParameterCount; ++i) words_[i] = to_word(default_value(i));
  }

  /// The values as the store writes them.
  const Words& words() const { return words_; }
  /// Takes values read from storage (start-up, not a user's set: no armed check, not
  /// counted as sets). A word outside its parameter's range (a table whose range changed
  /// under the same names and types) is replaced by the default and counted.
  void load_words(const Words& words) {
    for (std::size_t i = 0; i < kParameterCount; ++i) {
      const ParameterValue v = from_word(kParameterTable[i].type, words[i]);
      if (in_range(kParameterTable[i], v)) {
        words_[i] = words[i];
      } else {
        words_[i] = to_word(default_value(i));
        ++counters_.load_values_replaced;
      }
    }
  }

  const RegistryCounters& counters() const { return counters_; }

  static ParameterValue from_number(ParameterType type, float v) {
    switch (type) {
      case ParameterType::kReal: return ParameterValue::of_real(v);
      case ParameterType::kInteger: return ParameterValue::of_integer(static_cast<std::int32_t>(v));
      case ParameterType::kBoolean: return ParameterValue::of_boolean(v != 0.0F);
    }
    return ParameterValue{};
  }

 private:
  SetResult try_set(std::size_t index, const ParameterValue& value) {
    if (index >= kParameterCount) return SetResult::kUnknownParameter;
    const ParameterDescriptor& d = kParameterTable[index];
    if (value.type != d.type) return SetResult::kWrongType;
    if (!in_range(d, value)) return SetResult::kOutOfRange;
    if (armed()) return SetResult::kArmed;
    words_[index] = to_word(value);
    return SetResult::kOk;
  }

  static bool in_range(const ParameterDescriptor& d, const ParameterValue& v) {
    // NaN fails both comparisons; +-inf fails one: neither is ever stored. Integers are
    // compared as integers (the table's integer bounds are whole: static_assert).
    if (v.type == ParameterType::kReal) return v.real >= d.min_value && v.real <= d.max_value;
    return v.integer >= static_cast<std::int32_t>(d.min_value) && v.integer <= static_cast<std::int32_t>(d.max_value);
  }

  static std::uint32_t to_word(const ParameterValue& v) {
    return v.type == ParameterType::kReal ? std::bit_cast<std::uint32_t>(v.real)
                                          : static_cast<std::uint32_t>(v.integer);
  }
  static ParameterValue from_word(ParameterType type, std::uint32_t w) {
    ParameterValue v;
    v.type = type;
    if (type == ParameterType::kReal) {
      v.real = std::bit_cast<float>(w);
    } else {
      v.integer = static_cast<std::int32_t>(w);
    }
    return v;
  }

  ArmedPredicate is_armed_;
  const void* armed_context_;
  Words words_{};
  RegistryCounters counters_{};
};

}  // namespace fc::params
