# Plain data types shared with the plant (and later the CAN codec).
add_library(fc_interfaces INTERFACE)
target_include_directories(fc_interfaces INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The control core: templates over the scalar type, explicitly instantiated for
# double (reference) and float (FPU flight build). No heap: EIGEN_NO_MALLOC makes any
# dynamic Eigen allocation an assertion failure.
add_library(fc_core STATIC
  core_instantiations.cpp
)
target_include_directories(fc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fc_core PUBLIC fc_interfaces Eigen3::Eigen PRIVATE fc_warnings)
target_compile_definitions(fc_core PUBLIC EIGEN_NO_MALLOC)
# Its users link its float and double instantiations of the controller, the estimator and the
# reference (extern template at the end of their headers) instead of compiling their own in every
# unit: a third less CPU for the sanitizer build (docs/reliability.md section 7). Host only: the
# STM32F405 flight image instantiates its loops in its own -Os unit.
if(NOT CMAKE_CROSSCOMPILING)
  target_compile_definitions(fc_core PUBLIC FC_EXTERN_CORE_INSTANTIATIONS=1)
endif()
target_compile_options(fc_core PRIVATE -fno-exceptions -fno-rtti)
fc_hot_library(fc_core)

if(NOT CMAKE_CROSSCOMPILING)
  # The Q31.32 fixed-point core (docs/fixed-point.md): host only until the FPU-less target
  # image of issue 10 exists, so the STM32F405 build and its budgets are untouched.
  target_sources(fc_core PRIVATE core_instantiations_fixed.cpp)
endif()

# The CAN protocol (DroneCAN framing, RawCommand, the vehicle-state message).
add_subdirectory(protocol)

if(CMAKE_CROSSCOMPILING)
  # Per-function stack frames and call graphs for tools/stack_usage.py.
  target_compile_options(fc_core PRIVATE -fstack-usage -fcallgraph-info=su)
  target_compile_options(fc_protocol PRIVATE -fstack-usage -fcallgraph-info=su)
  # The STM32F405 flight image is added from hal/stm32f405, after the drivers it links.
endif()
