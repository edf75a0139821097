// An FPU-less image whose tick reaches floating point. It links and would run, but
// tools/fpu_free_check.py must REJECT it: tools/target passes only if the check fails on
// this image, and fails for that reason (a soft-float routine reached from
// FlightController<Q32>::tick through memset).
//
// The float call is linked into the tick the way a real mistake would get there: through
// a library routine the core calls. Eigen's zero-initialisation in the tick calls memset;
// this image's own memset (an object file's definition wins over newlib's archive member)
// scales its fill byte through a float, which pulls in __aeabi_i2f/__aeabi_fmul/__aeabi_f2uiz.
#include <cstddef>

#include "firmware/app/flight_controller.hpp"
#include "hal/stm32f405/startup.hpp"
#include "tests/target/m3_flight_setup.hpp"

extern template class fc::FlightController<fc::Q32>;

namespace {
volatile float g_fill_gain = 1.0f;
fc::FlightController<fc::Q32> g_controller;
}  // namespace

extern "C" void* memset(void* destination, int fill, std::size_t bytes) {
  const auto value = static_cast<unsigned char>(static_cast<float>(fill) * g_fill_gain);
  volatile unsigned char* p = static_cast<unsigned char*>(destination);
  for (std::size_t i = 0; i < bytes; ++i) p[i] = value;
  return destination;
}

[[noreturn]] void fc::hal::image_main() {
  g_controller.configure(fc::target::m3_config<fc::Q32>(fc::target::M3Profile::kPaper));
  const fc::VehicleState<fc::Q32> state{};
  g_controller.tick(state, fc::target::m3_reference<fc::Q32>(0));
  for (;;) {
  }
}
