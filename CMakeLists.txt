cmake_minimum_required(VERSION 3.25)
project(ppc_flight_control VERSION 0.1.0 LANGUAGES CXX)

# One control core, built for the host (reference double and FPU float) and, in later
# issues, for the STM32F405 and the emulated Cortex-M4F.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FC_BUILD_BENCHMARKS "Build the Google Benchmark speed reports" ON)
option(FC_WERROR "Treat warnings as errors" ON)
option(FC_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; preset fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE PATHS /usr/share/eigen3/cmake NO_CMAKE_FIND_ROOT_PATH)

# Warnings every target of this project compiles with (the issue's list, clean).
add_library(fc_warnings INTERFACE)
target_compile_options(fc_warnings INTERFACE
  -Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow -Wpedantic
  $<$<BOOL:${FC_WERROR}>:-Werror>)

# Extra compile options for the libraries that hold the simulation's and the controller's hot
# code (preset host-debug: -O1, docs/reliability.md section 7); empty elsewhere.
set(FC_HOT_LIBRARY_OPTIONS "" CACHE STRING "compile options added to the hot libraries")
function(fc_hot_library target)
  if(FC_HOT_LIBRARY_OPTIONS)
    target_compile_options(${target} PRIVATE ${FC_HOT_LIBRARY_OPTIONS})
  endif()
endfunction()

if(CMAKE_CROSSCOMPILING)
  # Cortex-M4F (preset stm32f405): the float core, the STM32F405 HAL, the flight image
  # and the emulated test images that run under qemu-system-arm.
  include(linker/no_heap.cmake)
  add_subdirectory(firmware)
  add_subdirectory(hal)
  add_subdirectory(tests/target)
else()
  add_subdirectory(firmware)
  add_subdirectory(hal)
  # The flight-controller process of the SIL: the firmware's Linux application.
  add_subdirectory(firmware/app/linux)
  add_subdirectory(sil)
  if(FC_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(FC_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
  endif()
endif()
