# Cross toolchain: arm-none-eabi-gcc (Debian gcc-arm-none-eabi) for the Cortex-M4F of the
# STM32F405, hardware single-precision FPU. Used by the `stm32f405` preset.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "")
set(CMAKE_OBJDUMP arm-none-eabi-objdump CACHE FILEPATH "")
# No host executables can run: let try_compile build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(FC_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${FC_CPU_FLAGS} -ffunction-sections -fdata-sections")
# No exceptions, no RTTI, no thread-safe statics (no locks on a bare-metal target).
# FC_MATH_OWN_FLOAT_TRIG: sin, cos and tan of a float from firmware/math/float_trigonometry.hpp,
# not newlib's (whose large-argument reduction is 3 kB of the 64 KiB image).
set(CMAKE_CXX_FLAGS_INIT
    "${FC_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -DFC_MATH_OWN_FLOAT_TRIG")
set(CMAKE_ASM_FLAGS_INIT "${FC_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${FC_CPU_FLAGS} -nostartfiles -specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
