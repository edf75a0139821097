// uavcan.equipment.safety.ArmingStatus (firmware/protocol/arming_status.hpp), both directions.
//
// Input: a frame as received (flags, id, dlc, 8 data bytes: fuzz_can_frame.hpp), the
// source node the listener asks for, then a status, transfer ID and node for the encoder.
// Invariants:
//   decode: a refused frame leaves the output untouched; kNotExtended iff the frame is
//           11-bit; accepted -> extended, 29-bit message ID of data type 1100 from the node
//           asked for (any when 0), DLC 2, a single-frame tail; the fields are the frame's,
//           and encoding them again gives the same two bytes and the same ID below the
//           priority bits (the listener takes any priority).
//   encode: from any node 1..127, a frame of DLC 2 that decodes again to what went in (the
//           transfer ID modulo 32), at the documented priority.
#include <cstdint>

#include "firmware/protocol/arming_status.hpp"
#include "tests/fuzz/fuzz_can_frame.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {
using namespace fc::protocol;

constexpr std::uint32_t kBelowPriorityMask = 0x00FFFFFFU;

void check_decode(const CanFrame& frame, std::uint8_t source_asked) {
  ArmingStatusFrame out;
  out.status = 0xA5;
  out.transfer_id = 0x5A;
  out.source_node_id = 0xC3;
  const ArmingStatusDecode r = decode_arming_status(frame, source_asked, out);
  FUZZ_CHECK((r == ArmingStatusDecode::kNotExtended) == !frame.extended);
  if (r != ArmingStatusDecode::kOk) {
    FUZZ_CHECK(out.status == 0xA5 && out.transfer_id == 0x5A && out.source_node_id == 0xC3);
    return;
  }
  const CanIdFields id = decode_can_id(frame.id);
  FUZZ_CHECK(frame.extended && id.fits_29_bits && !id.service_not_message);
  FUZZ_CHECK(id.data_type_id == kArmingStatusDataTypeId);
  FUZZ_CHECK(source_asked == 0 || id.source_node_id == source_asked);
  FUZZ_CHECK(frame.dlc == kArmingStatusDlc);
  const TailByte tail = decode_tail_byte(frame.data[1]);
  FUZZ_CHECK(tail.start_of_transfer && tail.end_of_transfer && !tail.toggle);
  FUZZ_CHECK(out.status == frame.data[0] && out.transfer_id == tail.transfer_id && out.source_node_id == id.source_node_id);
  const CanFrame again = encode_arming_status(out.status, out.transfer_id, out.source_node_id);
  FUZZ_CHECK((again.id & kBelowPriorityMask) == (frame.id & kBelowPriorityMask));
  FUZZ_CHECK(again.data[0] == frame.data[0] && again.data[1] == frame.data[1]);
}

void check_encode(std::uint8_t status, std::uint8_t transfer_id, std::uint8_t node) {
  const CanFrame frame = encode_arming_status(status, transfer_id, node);
  FUZZ_CHECK(frame.extended && frame.dlc == kArmingStatusDlc);
  FUZZ_CHECK(decode_can_id(frame.id).priority == kArmingStatusPriority);
  ArmingStatusFrame out;
  FUZZ_CHECK(decode_arming_status(frame, node, out) == ArmingStatusDecode::kOk);
  FUZZ_CHECK(out.status == status && out.transfer_id == (transfer_id & 31U) && out.source_node_id == node);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  const std::uint8_t flags = in.take<std::uint8_t>();
  const CanFrame frame = fc::fuzz::take_can_frame(in, flags);
  const std::uint8_t source_asked = (flags & 4U) != 0 ? static_cast<std::uint8_t>(in.take<std::uint8_t>() & 0x7FU) : 0;
  check_decode(frame, source_asked);

  const std::uint8_t status = in.take<std::uint8_t>();
  const std::uint8_t transfer_id = in.take<std::uint8_t>();
  const auto node = static_cast<std::uint8_t>(in.take<std::uint8_t>() % 127U + 1U);
  check_encode(status, transfer_id, node);
  return 0;
}
