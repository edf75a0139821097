// Controller side of the vehicle-state layout (codes in, float or double out).
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"
#include "firmware/protocol/vehicle_state_layout.hpp"

namespace fc::protocol {
namespace {

template <typename Scalar>
constexpr std::array<Scalar, kVehicleStateFieldCount> lsb_table() {
  std::array<Scalar, kVehicleStateFieldCount> t{};
  for (std::size_t i = 0; i < kVehicleStateFieldCount; ++i) t[i] = static_cast<Scalar>(kVehicleStateFields[i].lsb);
  return t;
}

// Built at compile time, so a float receiver multiplies by float constants and never
// touches double arithmetic (which the Cortex-M4F does in software).
template <typename Scalar>
constexpr std::array<Scalar, kVehicleStateFieldCount> kLsb = lsb_table<Scalar>();

}  // namespace

template <typename Scalar>
bool unpack_vehicle_state(const VehicleStatePayload& payload, VehicleState<Scalar>& state) {
  VehicleStateValues<Scalar> v{};
  std::size_t bit = 0;
  // Unrolled: each field's width and offset become constants, so each read is a few shifts
  // instead of the generic chunk loop (the 1 kHz drain decodes one state per tick;
  // docs/target.md "The flight application's 1 ms").
#pragma GCC unroll 12
  for (std::size_t i = 0; i < kVehicleStateFieldCount; ++i) {
    const VehicleStateField& f = kVehicleStateFields[i];
    const std::int32_t code = dsdl_read_signed(payload.data(), payload.size(), bit, f.bits);
    if (code == f.invalid_code()) return false;
    v[i] = static_cast<Scalar>(code) * kLsb<Scalar>[i];
    bit += f.bits;
  }
  state = unflatten_state(v);
  return true;
}

template bool unpack_vehicle_state<float>(const VehicleStatePayload&, VehicleState<float>&);
template bool unpack_vehicle_state<double>(const VehicleStatePayload&, VehicleState<double>&);

}  // namespace fc::protocol
