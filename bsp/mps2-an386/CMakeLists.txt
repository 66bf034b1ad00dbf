# The QEMU mps2-an386 image: startup, board, tick timer, and the RTHS test compiled in.
#
# The test is turned into C++ by the host tool (`rths export-target`), so the host build must
# exist first: `cmake --preset host && cmake --build build` before
# `cmake --preset mps2-an386 && cmake --build --preset mps2-an386` (the Makefile's `target`
# and the target tests do it in this order). See docs/target.md.
if(NOT DEFINED RTHS_HOST_BIN_DIR)
  message(FATAL_ERROR "RTHS_HOST_BIN_DIR is not set: it must name the host build's bin/ (the preset sets build/bin)")
endif()
set(RTHS_HOST_RTHS ${RTHS_HOST_BIN_DIR}/rths)
if(NOT EXISTS ${RTHS_HOST_RTHS})
  message(FATAL_ERROR "${RTHS_HOST_RTHS} does not exist: build the host first (cmake --preset host && cmake --build build)")
endif()

set(RTHS_TARGET_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json
    CACHE FILEPATH "The RTHS test compiled into the image (default: the thesis's worst case, H-infinity)")

set(RTHS_TARGET_Q31_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz-q31.json
    CACHE FILEPATH "The RTHS test compiled into the Q31 image (controller_arithmetic q31)")

set(RTHS_TARGET_4096_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz-4096.json
    CACHE FILEPATH "The RTHS test compiled into the 4096 Hz image (the tick rate comes from its rig file)")

set(RTHS_TARGET_ADAPTIVE_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-adaptive-5hz.json
    CACHE FILEPATH "The RTHS test compiled into the adaptive-tracking image (issue 14)")
set(RTHS_TARGET_MODE_BAND_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-mode-band-22hz.json
    CACHE FILEPATH "The RTHS test compiled into the split adaptive stage's image (issue 14)")

set(RTHS_TARGET_FRAME_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/frame-3storey-si-4096.json
    CACHE FILEPATH "The example lab test (3-storey SI frame, CSI actuator, 4096 Hz) compiled into its images")
set(RTHS_TARGET_FRAME10_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/frame-10storey-si-4096.json
    CACHE FILEPATH "The 10-DOF benchmark test (10-storey SI frame, CSI actuator, 4096 Hz)")

# `rths export-target TEST.json OUT.cpp`: a test as C++ data for an image.
set(RTHS_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(GLOB RTHS_EXAMPLE_RIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/rigs/*.json)
file(GLOB RTHS_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)
function(rths_export_test test_file output)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RTHS_GENERATED_DIR}
    COMMAND ${RTHS_HOST_RTHS} export-target ${test_file} ${output}
    DEPENDS ${RTHS_HOST_RTHS} ${test_file} ${RTHS_EXAMPLE_RIGS} ${RTHS_EXAMPLE_DESIGNS}
    COMMENT "Exporting ${test_file} for the image"
    VERBATIM)
endfunction()
set(RTHS_TARGET_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data.cpp)
rths_export_test(${RTHS_TARGET_TEST_FILE} ${RTHS_TARGET_TEST_SOURCE})
set(RTHS_TARGET_Q31_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_q31.cpp)
rths_export_test(${RTHS_TARGET_Q31_TEST_FILE} ${RTHS_TARGET_Q31_TEST_SOURCE})
set(RTHS_TARGET_FRAME_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_frame.cpp)
rths_export_test(${RTHS_TARGET_FRAME_TEST_FILE} ${RTHS_TARGET_FRAME_TEST_SOURCE})
set(RTHS_TARGET_FRAME10_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_frame10.cpp)
rths_export_test(${RTHS_TARGET_FRAME10_TEST_FILE} ${RTHS_TARGET_FRAME10_TEST_SOURCE})
set(RTHS_TARGET_4096_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_4096.cpp)
rths_export_test(${RTHS_TARGET_4096_TEST_FILE} ${RTHS_TARGET_4096_TEST_SOURCE})
set(RTHS_TARGET_ADAPTIVE_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_adaptive.cpp)
rths_export_test(${RTHS_TARGET_ADAPTIVE_TEST_FILE} ${RTHS_TARGET_ADAPTIVE_TEST_SOURCE})
set(RTHS_TARGET_MODE_BAND_TEST_SOURCE ${RTHS_GENERATED_DIR}/target_test_data_mode_band.cpp)
rths_export_test(${RTHS_TARGET_MODE_BAND_TEST_FILE} ${RTHS_TARGET_MODE_BAND_TEST_SOURCE})

set(RTHS_IMAGE_CODE
  ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/semihosting.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/decimal_format.cpp)
set(RTHS_IMAGE_SOURCES ${RTHS_IMAGE_CODE} ${RTHS_TARGET_TEST_SOURCE})
set(RTHS_LINKER_SCRIPT ${PROJECT_SOURCE_DIR}/linker/mps2-an386.ld)
# Every image's header names the version and commit it was built from, as the host tools do.
include(${PROJECT_SOURCE_DIR}/host-tools/command_line/build_identity.cmake)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/image_header.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/image_header.cpp @ONLY)
set(RTHS_IMAGE_HEADER_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/image_header.cpp)
find_program(RTHS_ARM_SIZE arm-none-eabi-size REQUIRED)

# Link options, map file and sealing of one image. Sealing: the flat binary of the link, its
# header (length, CRC-32) from the host tool, the header written back into the ELF, and the
# flashable binary from the sealed ELF. The ELF, the .bin and what `flash` loads are then the
# same bytes, and the startup code checks them.
function(rths_finish_image target output_name)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} SUFFIX .elf LINK_DEPENDS ${RTHS_LINKER_SCRIPT})
  target_sources(${target} PRIVATE ${RTHS_IMAGE_HEADER_SOURCE})
  # Frame sizes and call graphs (.su, .ci next to the objects) for tests/target/static_stack_depth.sh.
  target_compile_options(${target} PRIVATE -fstack-usage -fcallgraph-info=su)
  set(base ${CMAKE_CURRENT_BINARY_DIR}/${output_name})
  target_link_options(${target} PRIVATE -T${RTHS_LINKER_SCRIPT} -Wl,-Map=${base}.map -Wl,--print-memory-usage)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> ${base}.unsealed.bin
    COMMAND ${RTHS_HOST_RTHS} seal-image ${base}.unsealed.bin ${base}.header.bin
    COMMAND ${CMAKE_OBJCOPY} --update-section .image_header=${base}.header.bin $<TARGET_FILE:${target}>
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> ${base}.bin
    COMMAND ${RTHS_ARM_SIZE} $<TARGET_FILE:${target}>
    VERBATIM)
endfunction()

# The board's module, rths_board_mps2_an386 (bsp/CMakeLists.txt), gives the images their
# include paths: the specimen, the tick (and what the tick includes) and core, nothing else.
# Frame sizes and call graphs of every module's objects (tests/target/static_stack_depth.sh).
get_property(RTHS_MODULE_TARGETS GLOBAL PROPERTY RTHS_MODULES)
foreach(module ${RTHS_MODULE_TARGETS})
  get_target_property(module_type ${module} TYPE)
  if(module_type STREQUAL "STATIC_LIBRARY")
    target_compile_options(${module} PRIVATE -fstack-usage -fcallgraph-info=su)
  endif()
endforeach()

# The image: Cortex-M4F (AN386), `rths::real` = double in software, linked against the target's
# firmware modules and rths_specimen.
add_executable(rths_mps2_an386 ${RTHS_IMAGE_SOURCES})
target_link_libraries(rths_mps2_an386 PRIVATE rths_board_mps2_an386)
rths_finish_image(rths_mps2_an386 rths-mps2-an386)

# The same image code and libraries with another test: the thesis's worst case on a 4096 Hz
# rig. Nothing is compiled for the rate; the tick timer takes it from the exported rig
# configuration.
add_executable(rths_mps2_an386_4096 ${RTHS_IMAGE_CODE} ${RTHS_TARGET_4096_TEST_SOURCE})
target_link_libraries(rths_mps2_an386_4096 PRIVATE rths_board_mps2_an386)
rths_finish_image(rths_mps2_an386_4096 rths-mps2-an386-4096)
# The thesis's worst case with the adaptive amplitude and lead stage (issue 14): the same image
# code; the stage runs because the exported coefficient set asks for it.
add_executable(rths_mps2_an386_adaptive ${RTHS_IMAGE_CODE} ${RTHS_TARGET_ADAPTIVE_TEST_SOURCE})
target_link_libraries(rths_mps2_an386_adaptive PRIVATE rths_board_mps2_an386)
rths_finish_image(rths_mps2_an386_adaptive rths-mps2-an386-adaptive)
# The split adaptive stage (a pair for the band at the structure's mode) at 22 Hz, where it matters.
add_executable(rths_mps2_an386_mode_band ${RTHS_IMAGE_CODE} ${RTHS_TARGET_MODE_BAND_TEST_SOURCE})
target_link_libraries(rths_mps2_an386_mode_band PRIVATE rths_board_mps2_an386)
rths_finish_image(rths_mps2_an386_mode_band rths-mps2-an386-mode-band)
# The example lab test (examples/tests/frame-3storey-si-4096.json) on the M4F: bit for bit
# against the host.
add_executable(rths_mps2_an386_frame ${RTHS_IMAGE_CODE} ${RTHS_TARGET_FRAME_TEST_SOURCE})
target_link_libraries(rths_mps2_an386_frame PRIVATE rths_board_mps2_an386)
rths_finish_image(rths_mps2_an386_frame rths-mps2-an386-frame)

# Variants (issue 8), each compiled from the same sources with its own flags (so the firmware
# and specimen are rebuilt for it, not taken from the libraries above):
#  - rths-mps2-an386-float: the same M4F, `rths::real` = float (the FPU's own precision);
#  - rths-mps2-an500: the Cortex-M7 of QEMU's mps2-an500 (same memory map, timers and 25 MHz
#    clock as the AN386) with its double-precision FPU (fpv5-d16), `rths::real` = double;
#  - rths-mps2-an386-q31: the M4F with the controller and feedback filter in Q31
#    (RTHS_CONTROLLER_IS_Q31, firmware/signal/tracking_arithmetic.hpp), the rest in double,
#    running the same test with controller_arithmetic q31 (RTHS_TARGET_Q31_TEST_FILE), which
#    the host emulation runs bit for bit the same.
# The later -mcpu/-mfpu on the command line override the toolchain file's. The variants compile
# the modules' sources into the image with the repository root as include path: the layering
# is checked by the module targets above, which compile the same sources.
get_property(RTHS_FIRMWARE_SOURCE_LIST GLOBAL PROPERTY RTHS_FIRMWARE_SOURCES)
get_target_property(RTHS_SPECIMEN_SOURCE_LIST rths_specimen SOURCES)
function(rths_add_image_variant target output_name)
  cmake_parse_arguments(PARSE_ARGV 2 VARIANT "" "TEST_SOURCE" "FLAGS;DEFINITIONS")
  if(NOT VARIANT_TEST_SOURCE)
    set(VARIANT_TEST_SOURCE ${RTHS_TARGET_TEST_SOURCE})
  endif()
  add_executable(${target} ${RTHS_IMAGE_CODE} ${VARIANT_TEST_SOURCE} ${RTHS_FIRMWARE_SOURCE_LIST} ${RTHS_SPECIMEN_SOURCE_LIST})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${VARIANT_FLAGS})
  target_compile_definitions(${target} PRIVATE ${VARIANT_DEFINITIONS})
  target_link_options(${target} PRIVATE ${VARIANT_FLAGS})
  rths_finish_image(${target} ${output_name})
endfunction()
rths_add_image_variant(rths_mps2_an386_float rths-mps2-an386-float DEFINITIONS RTHS_REAL_IS_FLOAT)
rths_add_image_variant(rths_mps2_an500 rths-mps2-an500 FLAGS -mcpu=cortex-m7 -mfpu=fpv5-d16)
rths_add_image_variant(rths_mps2_an386_q31 rths-mps2-an386-q31 DEFINITIONS RTHS_CONTROLLER_IS_Q31
                       TEST_SOURCE ${RTHS_TARGET_Q31_TEST_SOURCE})

# Instructions per tick at 4096 Hz on the Cortex-M7 (double FPU) for 3 and 10 DOF (README,
# "Measured numbers"): the firmware and specimen compiled once for the M7, two images.
add_library(rths_m7_code STATIC ${RTHS_FIRMWARE_SOURCE_LIST} ${RTHS_SPECIMEN_SOURCE_LIST})
target_include_directories(rths_m7_code PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rths_m7_code PUBLIC -mcpu=cortex-m7 -mfpu=fpv5-d16)
foreach(frame frame frame10)
  string(TOUPPER ${frame} FRAME)
  add_executable(rths_mps2_an500_${frame} ${RTHS_IMAGE_CODE} ${RTHS_TARGET_${FRAME}_TEST_SOURCE})
  target_link_libraries(rths_mps2_an500_${frame} PRIVATE rths_m7_code)
  target_link_options(rths_mps2_an500_${frame} PRIVATE -mcpu=cortex-m7 -mfpu=fpv5-d16)
  rths_finish_image(rths_mps2_an500_${frame} rths-mps2-an500-${frame})
endforeach()

# `cmake --build --preset mps2-an386 --target flash`: programs a board through a GDB server
# (OpenOCD for a real probe: `openocd -f board/...cfg` listens on 3333), verifies every section
# and starts the image. tests/target/ flashes QEMU's GDB stub with the same script.
set(RTHS_GDB_SERVER "127.0.0.1:3333" CACHE STRING "host:port of the GDB server that `flash` programs through")
add_custom_target(flash
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flash_image.sh $<TARGET_FILE:rths_mps2_an386> ${RTHS_GDB_SERVER} detach
  DEPENDS rths_mps2_an386
  USES_TERMINAL
  VERBATIM)
# Images whose main is a test's (the fault scenarios, the substructure step benchmark) live
# with their tests; they are built here, in the same binary folders as before, with this
# board's startup, console and sealing.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/target-safety/image ${CMAKE_CURRENT_BINARY_DIR}/safety-scenarios)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/target-step-benchmark/image ${CMAKE_CURRENT_BINARY_DIR}/step-benchmark)

# The FreeRTOS images (issue 15; bsp/mps2-an386/rtos/, docs/target.md "FreeRTOS images"): the
# same test, the control tick in SysTick above the kernel, the node's other work in tasks. The
# kernel (FreeRTOS V11.3.0, MIT) is used in place from ../shared/third_party, never copied.
# Its sources are compiled into each image with that image's flags, as the firmware is for the
# variants above: the kernel's own CMake builds one port per build tree, and these images need
# two (GCC_ARM_CM4F for the M4F, GCC_ARM_CM7 r0p1 for the M7) with different -mcpu/-mfpu.
# No heap_N.c: configSUPPORT_DYNAMIC_ALLOCATION 0, and check_image_symbols.sh refuses malloc.
set(RTHS_FREERTOS_KERNEL_DIR ${PROJECT_SOURCE_DIR}/../shared/third_party/FreeRTOS-Kernel
    CACHE PATH "The FreeRTOS kernel's source tree, used in place (V11.3.0)")
if(NOT EXISTS ${RTHS_FREERTOS_KERNEL_DIR}/tasks.c)
  message(FATAL_ERROR "RTHS_FREERTOS_KERNEL_DIR=${RTHS_FREERTOS_KERNEL_DIR} holds no FreeRTOS kernel (tasks.c): "
                      "set it to a FreeRTOS-Kernel checkout (../shared/third_party/README.md)")
endif()
set(RTHS_RTOS_CODE
  ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rtos/rtos_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/semihosting.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/decimal_format.cpp
  ${PROJECT_SOURCE_DIR}/bsp/rtos/scripted_xcp_master.cpp)
set(RTHS_FREERTOS_SOURCES
  ${RTHS_FREERTOS_KERNEL_DIR}/tasks.c
  ${RTHS_FREERTOS_KERNEL_DIR}/queue.c
  ${RTHS_FREERTOS_KERNEL_DIR}/list.c)
function(rths_add_rtos_image target output_name port_dir)
  cmake_parse_arguments(PARSE_ARGV 3 VARIANT "" "TEST_SOURCE" "FLAGS;DEFINITIONS")
  if(NOT VARIANT_TEST_SOURCE)
    set(VARIANT_TEST_SOURCE ${RTHS_TARGET_TEST_SOURCE})
  endif()
  set(kernel_port ${RTHS_FREERTOS_KERNEL_DIR}/portable/GCC/${port_dir})
  add_executable(${target} ${RTHS_RTOS_CODE} ${VARIANT_TEST_SOURCE} ${RTHS_FIRMWARE_SOURCE_LIST} ${RTHS_SPECIMEN_SOURCE_LIST}
                 ${RTHS_FREERTOS_SOURCES} ${kernel_port}/port.c)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/rtos)
  target_include_directories(${target} SYSTEM PRIVATE ${RTHS_FREERTOS_KERNEL_DIR}/include ${kernel_port})
  target_compile_options(${target} PRIVATE ${VARIANT_FLAGS})
  target_compile_definitions(${target} PRIVATE ${VARIANT_DEFINITIONS})
  target_link_options(${target} PRIVATE ${VARIANT_FLAGS})
  # The kernel is third-party C: its own warnings are not this project's to fix.
  set_source_files_properties(${RTHS_FREERTOS_SOURCES} ${kernel_port}/port.c TARGET_DIRECTORY ${target}
                              PROPERTIES COMPILE_OPTIONS "-w")
  rths_finish_image(${target} ${output_name})
endfunction()
rths_add_rtos_image(rths_mps2_an386_rtos_q31 rths-mps2-an386-rtos-q31 ARM_CM4F DEFINITIONS RTHS_CONTROLLER_IS_Q31
                    TEST_SOURCE ${RTHS_TARGET_Q31_TEST_SOURCE})
rths_add_rtos_image(rths_mps2_an386_rtos_float rths-mps2-an386-rtos-float ARM_CM4F DEFINITIONS RTHS_REAL_IS_FLOAT)
rths_add_rtos_image(rths_mps2_an500_rtos rths-mps2-an500-rtos ARM_CM7/r0p1 FLAGS -mcpu=cortex-m7 -mfpu=fpv5-d16)
