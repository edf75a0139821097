// The flight controller's NodeStatus vendor code (firmware/app/flight_status_code.hpp): every
// mode, command kind and result survives the 16 bits, codes outside the enums are refused.
#include <gtest/gtest.h>

#include "firmware/app/flight_status_code.hpp"

namespace fc::protocol {
namespace {

TEST(FlightStatusCode, EveryModeKindAndResultRoundTripsAndInvalidCodesAreRefused) {
  for (std::size_t mode = 0; mode < app::kFlightModeCount; ++mode) {
    for (std::size_t kind = 0; kind < app::kCommandKindCount; ++kind) {
      for (std::size_t result = 0; result < app::kCommandResultCount; ++result) {
        const app::FlightStatusCode s{static_cast<app::FlightMode>(mode), static_cast<app::CommandKind>(kind),
                                      static_cast<app::CommandResult>(result), static_cast<std::uint8_t>(result % 8)};
        app::FlightStatusCode back;
        ASSERT_TRUE(app::unpack_flight_status(app::pack_flight_status(s), back));
        EXPECT_EQ(back.mode, s.mode);
        EXPECT_EQ(back.last_command, s.last_command);
        EXPECT_EQ(back.last_result, s.last_result);
        EXPECT_EQ(back.answer_count, s.answer_count);
      }
    }
  }
  app::FlightStatusCode out;
  EXPECT_FALSE(app::unpack_flight_status(0x0008, out));  // mode 8
  EXPECT_FALSE(app::unpack_flight_status(0x00A0, out));  // kind 10 (9: acknowledge-faults)
  EXPECT_FALSE(app::unpack_flight_status(0x1300, out));  // result 19 (18: esc-errors-rising)
  EXPECT_EQ(app::node_health_of(app::FlightMode::kFailsafeDescent), NodeHealth::kError);
  EXPECT_EQ(app::node_health_of(app::FlightMode::kFailsafeHold), NodeHealth::kWarning);
  EXPECT_EQ(app::node_health_of(app::FlightMode::kHover), NodeHealth::kOk);
}

}  // namespace
}  // namespace fc::protocol
