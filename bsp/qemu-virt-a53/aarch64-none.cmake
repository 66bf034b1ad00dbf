# Toolchain for the bare-metal Cortex-A53 image (QEMU `virt`, bsp/qemu-virt-a53/).
#
# Debian 12 has no aarch64-none-elf toolchain, so this uses the Linux cross compiler
# (package g++-aarch64-linux-gnu, host-tools/setup-debian.sh) freestanding: no C library, no
# start files, no libstdc++ beyond its headers; libgcc only. The few C functions the compiler
# may call (memcpy, memset, memmove, memcmp) are the image's own (freestanding_runtime.cpp).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(RTHS_TARGET_BOARD qemu-virt-a53 CACHE STRING "the board the target build is for")

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_ASM_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-A53 (Armv8-A) with its FPU and Advanced SIMD: double in hardware, IEEE-exact with
# contraction off (the project-wide -ffp-contract=off), so the run equals the host's bit for bit.
#  -mstrict-align: the image runs with the MMU off, where all memory is Device memory and an
#   unaligned access faults on the silicon;
#  -mno-outline-atomics: atomics inline (the outline helpers probe the Linux auxiliary vector);
#  -fno-math-errno: sqrt is the fsqrt instruction (correctly rounded, as the host's), no libm;
#  -fno-pic -mcmodel=small: one fixed load address, no dynamic relocation;
#  -ffreestanding is not used for C++ (it drops the hosted headers the firmware includes:
#   <cstring>, <atomic>, <cmath>); nothing from the C library is linked all the same.
set(RTHS_TARGET_CPU_FLAGS "-mcpu=cortex-a53 -mstrict-align -mno-outline-atomics -fno-math-errno -fno-pic -fno-stack-protector")
set(RTHS_TARGET_SECTION_FLAGS "-ffunction-sections -fdata-sections")

set(CMAKE_C_FLAGS_INIT "${RTHS_TARGET_CPU_FLAGS} ${RTHS_TARGET_SECTION_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${RTHS_TARGET_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${RTHS_TARGET_CPU_FLAGS} ${RTHS_TARGET_SECTION_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-asynchronous-unwind-tables")
# No C library, no crt files, a static non-PIE link; libgcc for what the compiler needs.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-nostdlib -nostartfiles -static -no-pie -Wl,--gc-sections -Wl,--build-id=none -Wl,--no-warn-rwx-segments")
set(CMAKE_CXX_STANDARD_LIBRARIES "-lgcc")
set(CMAKE_C_STANDARD_LIBRARIES "-lgcc")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
