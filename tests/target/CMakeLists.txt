# Images for the emulated Cortex-M4F (qemu-system-arm -M netduinoplus2): the same start-up
# and section layout as the flight image, the netduinoplus2 memory map (no CCM there).
set(FC_EMULATED_LINK_SCRIPTS
  -T${PROJECT_SOURCE_DIR}/linker/netduinoplus2_memory.ld
  -T${PROJECT_SOURCE_DIR}/linker/stm32f405_sections.ld)

if(CMAKE_SYSTEM_PROCESSOR STREQUAL "cortex-m3")
# --- The FPU-less Cortex-M3 images (issue 10; docs/fixed-point.md "On the Cortex-M3") ---
# Preset cortex-m3 (tools/toolchains/arm-none-eabi-cortex-m3.cmake): Cortex-M3 instruction
# set (ARMv7-M, no FP extension), soft-float ABI. Each image links the core and the plant
# from the object libraries below (no fc_core archive), so the tick the check reads is
# exactly what was compiled here.
# Compiled once, linked into the images that need them (OBJECT libraries: the .su/.ci
# files of tools/stack_usage.py stay beside each object).
function(fc_m3_flags target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE fc_interfaces Eigen3::Eigen fc_warnings)
  target_compile_definitions(${target} PRIVATE EIGEN_NO_MALLOC)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fstack-usage -fcallgraph-info=su)
endfunction()
add_library(m3_core_fixed OBJECT ${PROJECT_SOURCE_DIR}/firmware/core_instantiations_fixed.cpp)
add_library(m3_core_float OBJECT ${PROJECT_SOURCE_DIR}/firmware/core_instantiations.cpp)
add_library(m3_plant OBJECT
  ${PROJECT_SOURCE_DIR}/sil/plant/quadrotor_plant.cpp
  ${PROJECT_SOURCE_DIR}/sil/plant/disturbances.cpp
  ${PROJECT_SOURCE_DIR}/sil/experiment/run_metrics.cpp)
add_library(m3_harness OBJECT semihosting.cpp instruction_counter.cpp)
foreach(lib m3_core_fixed m3_core_float m3_plant m3_harness)
  fc_m3_flags(${lib})
endforeach()

function(fc_add_m3_image name)
  cmake_parse_arguments(M3 "" "" "SOURCES;OBJECTS;DEFINITIONS" ${ARGN})
  set(objects $<TARGET_OBJECTS:m3_harness> $<TARGET_OBJECTS:hal_stm32f405_startup>)
  foreach(lib IN LISTS M3_OBJECTS)
    list(APPEND objects $<TARGET_OBJECTS:${lib}>)
  endforeach()
  add_executable(${name} ${M3_SOURCES} ${objects})
  fc_m3_flags(${name})
  target_compile_definitions(${name} PRIVATE ${M3_DEFINITIONS})
  target_link_options(${name} PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
    -Wl,-Map=$<TARGET_FILE:${name}>.map -specs=nosys.specs)
  fc_forbid_heap(${name})
endfunction()

# The Q31.32 core on the M3, flying the helix (paper's and flight configuration).
fc_add_m3_image(emulated_fixed_flight SOURCES emulated_m3_flight.cpp OBJECTS m3_plant m3_core_fixed
  DEFINITIONS FC_M3_FIXED=1)
# The same flight with the float core on libgcc's soft float: the speed yardstick.
fc_add_m3_image(emulated_softfloat_flight SOURCES emulated_m3_flight.cpp OBJECTS m3_plant m3_core_float
  DEFINITIONS FC_M3_FIXED=0)
# The bit-exactness test's target side: the Q31.32 core fed the host's recorded states.
fc_add_m3_image(emulated_fixed_replay SOURCES emulated_fixed_replay.cpp OBJECTS m3_core_fixed)
# Instructions per Q31.32 operation (docs/fixed-point.md's cost table).
fc_add_m3_image(emulated_fixed_ops SOURCES emulated_fixed_ops.cpp)
# Must FAIL tools/fpu_free_check.py (see fpu_canary.cpp); excluded from `all`.
fc_add_m3_image(fpu_canary SOURCES fpu_canary.cpp OBJECTS m3_core_fixed)
set_target_properties(fpu_canary PROPERTIES EXCLUDE_FROM_ALL TRUE)
# The images tools/target runs, as one build target: `cmake --build --target A B C` builds
# A, then B, then C, one at a time, so the two control cores would not compile side by side.
add_custom_target(m3_images)
add_dependencies(m3_images emulated_fixed_flight emulated_softfloat_flight emulated_fixed_replay
  emulated_fixed_ops)
else()
# --- Cortex-M4F (preset stm32f405) ---
# The plant and the harness are compiled once and linked into the images that need them
# (OBJECT libraries, as on the M3: the .su/.ci files of tools/stack_usage.py stay beside
# each object, tools/target collects them with the image's own).
function(fc_m4f_flags target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE fc_core fc_protocol fc_warnings)
  target_compile_options(${target} PRIVATE -fstack-usage -fcallgraph-info=su)
endfunction()
add_library(m4f_plant OBJECT
  ${PROJECT_SOURCE_DIR}/sil/plant/quadrotor_plant.cpp
  ${PROJECT_SOURCE_DIR}/sil/plant/disturbances.cpp
  ${PROJECT_SOURCE_DIR}/sil/experiment/run_metrics.cpp)
add_library(m4f_harness OBJECT instruction_counter.cpp semihosting.cpp)
foreach(lib m4f_plant m4f_harness)
  fc_m4f_flags(${lib})
endforeach()

# fc_add_m4f_image(NAME SOURCES... [OBJECTS LIB...] [DEFINITIONS DEF...]): an emulated
# image of the image's own sources, the harness, the object libraries named and start-up,
# linked in that order, with the core and the protocol from their archives, its map next
# to the ELF, and no heap: the controller is the product and must not allocate even here;
# the plant and the metrics (test infrastructure) do not either.
function(fc_add_m4f_image name)
  cmake_parse_arguments(M4F "" "" "SOURCES;OBJECTS;DEFINITIONS" ${ARGN})
  set(objects $<TARGET_OBJECTS:m4f_harness>)
  foreach(lib IN LISTS M4F_OBJECTS)
    list(APPEND objects $<TARGET_OBJECTS:${lib}>)
  endforeach()
  add_executable(${name} ${M4F_SOURCES} ${objects} $<TARGET_OBJECTS:hal_stm32f405_startup>)
  fc_m4f_flags(${name})
  target_compile_definitions(${name} PRIVATE ${M4F_DEFINITIONS})
  target_link_options(${name} PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
    -Wl,-Map=$<TARGET_FILE:${name}>.map -specs=nosys.specs)
  fc_forbid_heap(${name})
endfunction()

# The helix flight of the issue: per-tick instruction counts, flight metrics, stack.
fc_add_m4f_image(emulated_helix_flight SOURCES emulated_helix_flight.cpp OBJECTS m4f_plant)
# The paper's and the flight configuration's helix through tick(), the float core with the
# FPU (the source the M3 images are built from; report.json `flight_configuration`).
fc_add_m4f_image(emulated_profiles_flight SOURCES emulated_m3_flight.cpp OBJECTS m4f_plant
  DEFINITIONS FC_M3_FIXED=0)
# The estimator, both loops and the CAN work on the frames of a host-recorded estimator-fed
# flight (estimator_replay_record.cpp); no plant in the image (docs/target.md).
fc_add_m4f_image(emulated_estimator_replay SOURCES emulated_estimator_replay.cpp)

# The flight image's per-tick work, counted per part over a scripted mission: the image's own
# -Os loops (flight_loops_stm32f405) and the link's receiving side compiled as in the image
# (vehicle_state_input_stm32f405), linked before anything else that could bring another copy of
# their inline and template functions; the HAL and the CAN side stood in for
# (emulated_flight_timing.cpp). A mission with 10 s of lemniscate (tools/target) and one with an
# hour of it (tools/target --long), both with 30 s of helix.
function(fc_add_timing_image name lemniscate_s)
  add_executable(${name} $<TARGET_OBJECTS:flight_loops_stm32f405> $<TARGET_OBJECTS:vehicle_state_input_stm32f405>
    emulated_flight_timing.cpp
    $<TARGET_OBJECTS:m4f_harness> $<TARGET_OBJECTS:hal_stm32f405_startup>)
  fc_m4f_flags(${name})
  target_compile_definitions(${name} PRIVATE FC_TIMING_LEMNISCATE_S=${lemniscate_s})
  target_link_options(${name} PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
    -Wl,-Map=$<TARGET_FILE:${name}>.map -specs=nosys.specs)
  fc_forbid_heap(${name})
endfunction()
fc_add_timing_image(emulated_flight_timing 10)
fc_add_timing_image(emulated_flight_timing_long 3600)
set_target_properties(emulated_flight_timing_long PROPERTIES EXCLUDE_FROM_ALL TRUE)
# The comparison of tools/target --long: the same mission with the same sources compiled at
# -O3 here (the image directory's -O2/-Os properties do not reach this one) instead of the
# image's objects.
add_executable(emulated_flight_timing_o3 EXCLUDE_FROM_ALL
  ${PROJECT_SOURCE_DIR}/firmware/app/stm32f405/flight_loops.cpp
  ${PROJECT_SOURCE_DIR}/firmware/app/stm32f405/flight_boot.cpp
  ${PROJECT_SOURCE_DIR}/firmware/app/stm32f405/vehicle_state_input.cpp
  emulated_flight_timing.cpp $<TARGET_OBJECTS:m4f_harness> $<TARGET_OBJECTS:hal_stm32f405_startup>)
fc_m4f_flags(emulated_flight_timing_o3)
target_compile_options(emulated_flight_timing_o3 PRIVATE -O3)
target_link_options(emulated_flight_timing_o3 PRIVATE ${FC_EMULATED_LINK_SCRIPTS}
  -Wl,-Map=$<TARGET_FILE:emulated_flight_timing_o3>.map -specs=nosys.specs)
fc_forbid_heap(emulated_flight_timing_o3)

# Must fail to link (see heap_canary.cpp); excluded from `all`.
add_executable(heap_canary EXCLUDE_FROM_ALL heap_canary.cpp $<TARGET_OBJECTS:hal_stm32f405_startup>)
target_include_directories(heap_canary PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(heap_canary PRIVATE ${FC_EMULATED_LINK_SCRIPTS} -specs=nosys.specs)
fc_forbid_heap(heap_canary)
endif()
