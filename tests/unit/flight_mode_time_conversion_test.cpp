// The mode machine's seconds -> whole microseconds for float (flight_mode_machine.hpp
// mode_detail::s_to_us): the same truncation as a plain float -> uint64 conversion (which on the
// Cortex-M4F is libgcc's soft-double __aeabi_f2ulz), on both sides of 2^32 us.
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/app/flight_mode_machine.hpp"

namespace fc::app {
namespace {

TEST(FlightModeTimeConversion, FloatMatchesTheDirectConversionAcrossTwoToThe32) {
  const float seconds[] = {1e-6F, 0.05F, 0.5F, 0.6F, 1.0F, 4.0F, 10.0F, 60.0F, 4294.0F, 4294.9673F, 4295.0F,
                           5000.0F, 1e5F, 3.7e6F, 1.8e10F};
  for (float s : seconds) {
    const auto direct = static_cast<std::uint64_t>(s * 1e6F + 0.5F);
    EXPECT_EQ(mode_detail::s_to_us(s), direct) << s;
  }
  // Every float in [4290 s, 4300 s] (the 2^32 us boundary is 4294.967 s), one ulp apart.
  for (float s = 4290.0F; s < 4300.0F; s = __builtin_nextafterf(s, 1e9F)) {
    ASSERT_EQ(mode_detail::s_to_us(s), static_cast<std::uint64_t>(s * 1e6F + 0.5F)) << s;
  }
}

TEST(FlightModeTimeConversion, KnownValues) {
  EXPECT_EQ(mode_detail::s_to_us(0.05F), 50'000U);
  EXPECT_EQ(mode_detail::s_to_us(0.6F), 600'000U);
  EXPECT_EQ(mode_detail::s_to_us(60.0F), 60'000'000U);
  EXPECT_EQ(mode_detail::s_to_us(0.05), 50'000U);
}

}  // namespace
}  // namespace fc::app
