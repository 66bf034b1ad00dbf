# rths: real-time hybrid simulation control image and host tools.
#
# One tree, two kinds of build (see CMakePresets.json):
#  - host: the firmware compiled for Linux, the host-emulation board, the host tools, the tests
#  - mps2-an386: the same firmware cross-compiled for a Cortex-M4F and linked into a QEMU image
cmake_minimum_required(VERSION 3.25)
project(rths VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Floating-point contraction (fused multiply-add) is switched off on every build: with it off,
# IEEE double arithmetic gives the same bits on x86-64 (SSE2) and on the Cortex-M (soft double),
# which is what lets the host and target runs of one configuration be compared bit for bit.
add_compile_options(-ffp-contract=off -Wall -Wextra)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(RTHS_TARGET_BUILD ON)
else()
  set(RTHS_TARGET_BUILD OFF)
endif()

if(NOT RTHS_TARGET_BUILD)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

add_subdirectory(firmware)
add_subdirectory(drivers)
add_subdirectory(bsp)

if(NOT RTHS_TARGET_BUILD)
  add_subdirectory(host-tools)
  enable_testing()
  # The sanitizer presets (asan, tsan) label every test with the sanitizer too, so that CTest's
  # label summary shows what ran under it.
  set(RTHS_SANITIZER_LABEL "" CACHE STRING "extra label of every test: the sanitizer of this build (asan, tsan)")
  if(RTHS_SANITIZER_LABEL)
    set_property(DIRECTORY APPEND PROPERTY LABELS ${RTHS_SANITIZER_LABEL})
  endif()
  add_subdirectory(tests)
endif()
