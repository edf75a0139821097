# Images for the emulated Cortex-M4F (qemu-system-arm -M netduinoplus2): the same start-up
# and section layout as the flight image, the netduinoplus2 memory map (no CCM there).
set(FC_EMULATED_LINK_SCRIPTS
  -T${PROJECT_SOURCE_DIR}/linker/netduinoplus2_memory.ld
  -T${PROJECT_SOURCE_DIR}/linker/stm32f405_sections.ld)

if(CMAKE_SYSTEM_PROCESSOR STREQUAL "cortex-m3")
# --- The FPU-less Cortex-M3 images (issue 10; docs/fixed-point.md "On the Cortex-M3") ---
# Preset cortex-m3 (tools/toolchains/arm-none-eabi-cortex-m3.cmake): Cortex-M3 instruction
# set (ARMv7-M, no FP extension), soft-float ABI. Each image compiles the core's sources
# itself (no fc_core archive), so the tick the check reads is exactly what was compiled here.
function(fc_add_m3_image name)
  cmake_parse_arguments(M3 "" "" "SOURCES;DEFINITIONS" ${ARGN})
  add_executable(${name} ${M3_SOURCES} semihosting.cpp instruction_counter.cpp
    $<TARGET_OBJECTS:hal_stm32f405_startup>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fc_interfaces Eigen3::Eigen fc_warnings)
  target_compile_definitions(${name} PRIVATE EIGEN_NO_MALLOC ${M3_DEFINITIONS})
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti -fstack-usage -fcallgraph-info=su)
  target_link_options(${name} PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
    -Wl,-Map=$<TARGET_FILE:${name}>.map -specs=nosys.specs)
  fc_forbid_heap(${name})
endfunction()

set(FC_M3_PLANT_SOURCES
  ${PROJECT_SOURCE_DIR}/sil/plant/quadrotor_plant.cpp
  ${PROJECT_SOURCE_DIR}/sil/plant/disturbances.cpp
  ${PROJECT_SOURCE_DIR}/sil/experiment/run_metrics.cpp)

# The Q31.32 core on the M3, flying the helix (paper's and flight configuration).
fc_add_m3_image(emulated_fixed_flight
  SOURCES emulated_m3_flight.cpp ${FC_M3_PLANT_SOURCES} ${PROJECT_SOURCE_DIR}/firmware/core_instantiations_fixed.cpp
  DEFINITIONS FC_M3_FIXED=1)
# The same flight with the float core on libgcc's soft float: the speed yardstick.
fc_add_m3_image(emulated_softfloat_flight
  SOURCES emulated_m3_flight.cpp ${FC_M3_PLANT_SOURCES} ${PROJECT_SOURCE_DIR}/firmware/core_instantiations.cpp
  DEFINITIONS FC_M3_FIXED=0)
# The bit-exactness test's target side: the Q31.32 core fed the host's recorded states.
fc_add_m3_image(emulated_fixed_replay
  SOURCES emulated_fixed_replay.cpp ${PROJECT_SOURCE_DIR}/firmware/core_instantiations_fixed.cpp)
# Instructions per Q31.32 operation (docs/fixed-point.md's cost table).
fc_add_m3_image(emulated_fixed_ops SOURCES emulated_fixed_ops.cpp)
# Must FAIL tools/fpu_free_check.py (see fpu_canary.cpp); excluded from `all`.
fc_add_m3_image(fpu_canary
  SOURCES fpu_canary.cpp ${PROJECT_SOURCE_DIR}/firmware/core_instantiations_fixed.cpp)
set_target_properties(fpu_canary PROPERTIES EXCLUDE_FROM_ALL TRUE)
else()
# Cortex-M4F (preset stm32f405).

add_executable(emulated_helix_flight
  emulated_helix_flight.cpp
  instruction_counter.cpp
  semihosting.cpp
  ${PROJECT_SOURCE_DIR}/sil/plant/quadrotor_plant.cpp
  ${PROJECT_SOURCE_DIR}/sil/plant/disturbances.cpp
  ${PROJECT_SOURCE_DIR}/sil/experiment/run_metrics.cpp
  $<TARGET_OBJECTS:hal_stm32f405_startup>)
target_include_directories(emulated_helix_flight PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(emulated_helix_flight PRIVATE fc_core fc_protocol fc_warnings)
target_compile_options(emulated_helix_flight PRIVATE -fstack-usage -fcallgraph-info=su)
target_link_options(emulated_helix_flight PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
  -Wl,-Map=$<TARGET_FILE:emulated_helix_flight>.map -specs=nosys.specs)
# The controller is the product and must not allocate even here; the plant and the
# metrics (test infrastructure) do not either.
fc_forbid_heap(emulated_helix_flight)

# Must fail to link (see heap_canary.cpp); excluded from `all`.
add_executable(heap_canary EXCLUDE_FROM_ALL heap_canary.cpp $<TARGET_OBJECTS:hal_stm32f405_startup>)
target_include_directories(heap_canary PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(heap_canary PRIVATE ${FC_EMULATED_LINK_SCRIPTS} -specs=nosys.specs)
fc_forbid_heap(heap_canary)
endif()
