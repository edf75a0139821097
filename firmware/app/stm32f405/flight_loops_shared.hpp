// What the boot (flight_boot.cpp, compiled for size) hands the loops (flight_loops.cpp,
// compiled for speed): the flight application it built and configured in static storage, and
// the two facts the 1 kHz interrupt reads. Written by prepare_flight_loops() before the tick
// starts; read-only afterwards, except the application, which only the loops drive.
#pragma once

#include <cstdint>

#include "firmware/app/flight_application.hpp"
#include "firmware/app/stm32f405/static_object.hpp"

namespace fc::app::loops_detail {

extern StaticObject<FlightApplication<float>> g_app;
extern std::uint32_t g_position_divider;  ///< the controller's position_divider
extern bool g_configured;                 ///< the application accepted its configuration

}  // namespace fc::app::loops_detail
