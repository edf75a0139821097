# Start-up shared by every STM32F405 image (flight and emulated).
add_library(hal_stm32f405_startup OBJECT startup.cpp)
target_include_directories(hal_stm32f405_startup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hal_stm32f405_startup PRIVATE fc_warnings)

# The STM32F405 drivers: clock tree, 1 kHz tick and time base, bxCAN1, watchdog, fault
# capture, reset cause, SPI1 (and the ICM-42688-P driver over it, compiled but not yet
# called by the image). An OBJECT library, not an archive: the interrupt handlers here
# override start-up's weak defaults, and an archive member is only pulled in when
# something else references it (a weak definition already satisfies the vector table).
add_library(hal_stm32f405 OBJECT
  bxcan.cpp
  clock.cpp
  fault.cpp
  reset_cause.cpp
  spi1.cpp
  spi1_icm42688p.cpp
  tick_timer.cpp
  watchdog.cpp)
target_include_directories(hal_stm32f405 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hal_stm32f405 PRIVATE fc_warnings)
# Frames and call graph for tools/stack_usage.py (no effect on the code).
target_compile_options(hal_stm32f405 PRIVATE -fstack-usage -fcallgraph-info=su)
# Boot-time drivers for size (they run once, before the tick): the flight image's flash goes to
# the flight application (firmware/app/stm32f405/README.md "Size").
set_source_files_properties(clock.cpp fault.cpp reset_cause.cpp watchdog.cpp PROPERTIES COMPILE_OPTIONS "-Os")

# The flight image: its drivers are defined above, so it is added after them.
add_subdirectory(${PROJECT_SOURCE_DIR}/firmware/app/stm32f405 ${CMAKE_BINARY_DIR}/firmware/app/stm32f405)
