// The flight image's boot half of the loops: the application built in place and configured,
// once, before the tick starts. Compiled for size (-Os, CMakeLists.txt): the constructors,
// configure() and the configuration checks it instantiates are about 5 kB of code that runs
// once, where flight_loops.cpp's -O2 would add 1.5 kB for no time that matters
// (docs/target.md "The 1 kHz path for speed").
#include "firmware/app/stm32f405/flight_loops.hpp"
#include "firmware/app/stm32f405/flight_loops_shared.hpp"

namespace fc::app {

namespace loops_detail {
__attribute__((section(".ccm_bss"))) StaticObject<FlightApplication<float>> g_app;
std::uint32_t g_position_divider = 5;
bool g_configured = false;
}  // namespace loops_detail

namespace {
__attribute__((section(".ccm_bss"))) StaticObject<FlightControllerConfig<float>> g_config;
/// FlightModeConfig's defaults, a constant in flash (no code builds it).
constexpr FlightModeConfig<float> kModeConfig{};
__attribute__((section(".ccm_bss"))) StaticObject<ReferenceTrajectory<float>::Params> g_reference_shapes;
}  // namespace

FlightControllerConfig<float> flight_image_configuration() {
  FlightControllerConfig<float> config = FlightControllerConfig<float>::flight();
  config.position_law = PositionLawKind::kPpcNdicHdo;
  return config;
}

FlightApplication<float>::ConfigureResult prepare_flight_loops() {
  FlightApplication<float>& app = loops_detail::g_app.construct();
  // The configurations (several hundred bytes each) are built in static storage, not on the
  // start-up stack: the static stack bound stacks every interrupt level on top of it.
  const FlightControllerConfig<float>& config = g_config.construct_from(flight_image_configuration);
  const auto result = app.configure(config, kModeConfig, g_reference_shapes.construct());
  loops_detail::g_position_divider = static_cast<std::uint32_t>(config.position_divider);
  loops_detail::g_configured = result == FlightApplication<float>::ConfigureResult::kOk;
  return result;
}

}  // namespace fc::app
