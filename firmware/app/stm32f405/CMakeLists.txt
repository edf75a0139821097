# The STM32F405 flight image (flight_stm32f405.elf, .bin, .hex, .map, .size.txt) and its
# QEMU smoke variant (flight_netduinoplus2_smoke.elf). Cross build only.

# Every object of the image gets frames and call graphs for tools/stack_usage.py (fc_core
# and fc_protocol get them from firmware/CMakeLists.txt).
set(FC_STACK_INFO -fstack-usage -fcallgraph-info=su)

# The loops (flight_loops_stm32f405), shared by the flight image, the smoke image and the emulated
# timing image (tests/target/emulated_flight_timing.cpp, which counts this very object); the boot
# sequence (flight_app_stm32f405), flight and smoke image. The link's receiving side is compiled
# per image (as a source of each, so the images keep their link order); the timing image's copy,
# vehicle_state_input_stm32f405, has the same source and flags (tools/target_report.py checks that
# every function it shares with the flight image has the same size).
add_library(flight_loops_stm32f405 OBJECT flight_loops.cpp flight_boot.cpp)
add_library(flight_app_stm32f405 OBJECT image_main.cpp)
add_library(vehicle_state_input_stm32f405 OBJECT vehicle_state_input.cpp)
foreach(lib flight_loops_stm32f405 flight_app_stm32f405 vehicle_state_input_stm32f405)
  target_include_directories(${lib} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${lib} PRIVATE fc_core fc_protocol fc_warnings)
  target_compile_options(${lib} PRIVATE ${FC_STACK_INFO})
endforeach()
# The interrupts' work for speed, the boot for size: flight_loops.cpp (the mode machine, the
# references and the controller's loops it instantiates) at -O2, flight_boot.cpp (the
# constructors and configure() it instantiates) at -Os. At -O3 the image was 61 kB, beyond what
# leaves room for the estimator tools/target projects into the 64 KiB budget; at -O2 with newlib's
# sinf/cosf it was too (README.md "Size", docs/target.md "The 1 kHz path for speed"). The
# emulated helix, profiles and estimator images measure the core's -O3 copies;
# emulated_flight_timing counts these.
set_source_files_properties(flight_loops.cpp PROPERTIES COMPILE_OPTIONS "-O2")
set_source_files_properties(flight_boot.cpp PROPERTIES COMPILE_OPTIONS "-Os")
# At -Os GCC calls Eigen's per-coefficient helpers out of line (EIGEN_STRONG_INLINE is plain
# `inline` on GCC): forced inline in both files (one definition of each helper in the image).
set_source_files_properties(flight_loops.cpp flight_boot.cpp PROPERTIES
  COMPILE_DEFINITIONS "EIGEN_STRONG_INLINE=__attribute__((always_inline)) inline")
# The boot and the transmit glue for size; the receivers' per-frame glue (state, command,
# esc.Status: up to 16 frames per 1 ms) at -O3, +384 B over -Os (README "Timing").
set_source_files_properties(vehicle_link.cpp image_main.cpp PROPERTIES COMPILE_OPTIONS "-Os")
set_source_files_properties(vehicle_state_input.cpp PROPERTIES COMPILE_OPTIONS "-O3")

# fc_image(NAME MEMORY_LD SOURCES...): one linked image with its map, next to the ELF.
function(fc_image name memory_ld)
  add_executable(${name} ${ARGN}
    $<TARGET_OBJECTS:flight_loops_stm32f405>
    $<TARGET_OBJECTS:flight_app_stm32f405>
    $<TARGET_OBJECTS:hal_stm32f405>
    $<TARGET_OBJECTS:hal_stm32f405_startup>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fc_core fc_protocol fc_warnings)
  target_compile_options(${name} PRIVATE ${FC_STACK_INFO})
  target_link_options(${name} PRIVATE
    -T${PROJECT_SOURCE_DIR}/linker/${memory_ld}
    -T${PROJECT_SOURCE_DIR}/linker/stm32f405_sections.ld
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map
    -Wl,--print-memory-usage)
  fc_forbid_heap(${name})
endfunction()

fc_image(flight_stm32f405 stm32f405_memory.ld vehicle_link.cpp vehicle_state_input.cpp idle_wfi.cpp)
add_custom_command(TARGET flight_stm32f405 POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:flight_stm32f405> ${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.bin
  COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:flight_stm32f405> ${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.hex
  COMMAND ${CMAKE_COMMAND} -DSIZE_TOOL=${CMAKE_SIZE} -DELF=$<TARGET_FILE:flight_stm32f405>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.size.txt
          -DFLASH_BUDGET=65536 -DRAM_BUDGET=16384
          -P ${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.bin ${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.hex
             ${CMAKE_CURRENT_BINARY_DIR}/flight_stm32f405.size.txt
  VERBATIM)

# QEMU netduinoplus2 smoke image: the same loops, HAL and boot, CCM sections in SRAM (QEMU
# has no CCM), a synthetic vehicle behind the real protocol code, semihosting output
# (tests/target/semihosting.cpp). Run:
#   qemu-system-arm -M netduinoplus2 -nographic -semihosting-config enable=on,target=native \
#     -icount shift=0,sleep=off -kernel build/stm32f405/firmware/app/stm32f405/flight_netduinoplus2_smoke.elf
fc_image(flight_netduinoplus2_smoke netduinoplus2_memory.ld
  smoke/smoke_vehicle_link.cpp
  smoke/smoke_ground_station.cpp
  vehicle_state_input.cpp
  smoke/smoke_idle.cpp
  ${PROJECT_SOURCE_DIR}/tests/target/semihosting.cpp)
