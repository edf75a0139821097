// The vocabulary of the parameter registry: a parameter's type, its value, its description,
// and the reasons a set is refused. Plain data, no heap; shared by the registry, the DroneCAN
// service (firmware/app/parameter_service.hpp) and the flash store.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fc::params {

/// The three kinds of value uavcan.protocol.param.Value carries that a flight parameter uses
/// (the string kind is not used: a string request is refused as the wrong type).
enum class ParameterType : std::uint8_t { kInteger, kReal, kBoolean };

constexpr std::string_view parameter_type_name(ParameterType t) {
  switch (t) {
    case ParameterType::kInteger: return "integer";
    case ParameterType::kReal: return "real";
    case ParameterType::kBoolean: return "boolean";
  }
  return "unknown";
}

/// A value as the registry stores it: real as float32 (what DroneCAN's real_value is),
/// integer as int32 (every integer parameter's range fits), boolean as 0/1.
struct ParameterValue {
  ParameterType type = ParameterType::kReal;
  std::int32_t integer = 0;  ///< kInteger, kBoolean (0 or 1)
  float real = 0.0F;         ///< kReal

  static constexpr ParameterValue of_real(float v) { return ParameterValue{ParameterType::kReal, 0, v}; }
  static constexpr ParameterValue of_integer(std::int32_t v) { return ParameterValue{ParameterType::kInteger, v, 0.0F}; }
  static constexpr ParameterValue of_boolean(bool v) {
    return ParameterValue{ParameterType::kBoolean, v ? 1 : 0, 0.0F};
  }
  /// The value as a float, whatever its type (for applying it; exact for every integer
  /// parameter's range, |x| < 2^24). Float, not double: the flight image has no double code.
  constexpr float as_number() const { return type == ParameterType::kReal ? real : static_cast<float>(integer); }
};

/// One row of the parameter table. min/max bound every type (a boolean is 0..1, an integer
/// parameter's bounds are whole numbers). The range is what the code stays defined for (no
/// division by zero, no negative time), not what flies well; the defaults are the flight
/// configuration's. float32: the precision a real parameter is stored and sent in.
struct ParameterDescriptor {
  std::string_view name;  ///< <= 92 bytes (uavcan.protocol.param.GetSet name)
  ParameterType type;
  std::string_view units;  ///< SI, "1" for a ratio, "" for a switch or a count
  float default_value;
  float min_value;
  float max_value;
  std::string_view description;
};

/// Why a set was refused (or kOk). The registry counts every result.
enum class SetResult : std::uint8_t {
  kOk,
  kUnknownParameter,  ///< no parameter with that name or index
  kWrongType,         ///< the value's type is not the parameter's (no implicit conversion)
  kOutOfRange,        ///< below min, above max, or not finite
  kArmed,             ///< the vehicle is armed: parameters change only on the ground, disarmed
};
inline constexpr std::size_t kSetResultCount = 5;

constexpr std::string_view set_result_name(SetResult r) {
  switch (r) {
    case SetResult::kOk: return "ok";
    case SetResult::kUnknownParameter: return "unknown-parameter";
    case SetResult::kWrongType: return "wrong-type";
    case SetResult::kOutOfRange: return "out-of-range";
    case SetResult::kArmed: return "armed";
  }
  return "unknown";
}

}  // namespace fc::params
