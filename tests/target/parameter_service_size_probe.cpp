// Size probe of the parameter path as the image would link it (registry, flash store over the
// chip's FlashBus, the service, apply_parameters<float>): compiled by hand for the Cortex-M4F,
// not part of any build yet (docs/parameters.md, "Sizes", has the command and the numbers).
#include "firmware/app/parameter_service.hpp"
#include "firmware/parameters/apply_parameters.hpp"
#include "hal/stm32f405/flash_bus.hpp"
using Bus = fc::hal::stm32f405::FlashBus;
namespace {
Bus bus;
fc::params::ParameterRegistry registry;
fc::params::ParameterStore<Bus> store(bus);
fc::app::FlashParameterStorage<Bus> storage(store);
fc::app::ParameterService<fc::app::FlashParameterStorage<Bus>> service(10, registry, storage);
fc::app::ResponseFrames out;
}
extern "C" std::size_t params_handle(const fc::protocol::CanFrame& f, std::uint64_t t) { return service.handle(f, t, out); }
extern "C" int params_load() { return static_cast<int>(store.load(registry)); }
extern "C" bool params_apply(fc::params::FlightParameters<float>* p) { *p = fc::params::apply_parameters<float>(registry); return p->valid; }
