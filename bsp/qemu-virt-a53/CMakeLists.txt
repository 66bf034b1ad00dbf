# The bare-metal Cortex-A53 image for QEMU's virt machine with the CTU CAN FD controller
# (issue 16, docs/qemu-virt-a53.md). Built by its own preset (qemu-virt-a53) after the host build,
# whose `rths export-target` turns the test into C++ for the image, as for the Cortex-M images.
if(NOT DEFINED RTHS_HOST_BIN_DIR)
  message(FATAL_ERROR "RTHS_HOST_BIN_DIR is not set: it must name the host build's bin/ (the preset sets build/bin)")
endif()
set(RTHS_HOST_RTHS ${RTHS_HOST_BIN_DIR}/rths)
if(NOT EXISTS ${RTHS_HOST_RTHS})
  message(FATAL_ERROR "${RTHS_HOST_RTHS} does not exist: build the host first (cmake --preset host && cmake --build build)")
endif()
enable_language(ASM)

set(RTHS_TARGET_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json
    CACHE FILEPATH "The RTHS test compiled into the image (default: the thesis's worst case, H-infinity)")
set(RTHS_TARGET_ADAPTIVE_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-adaptive-5hz.json
    CACHE FILEPATH "The RTHS test compiled into the adaptive-tracking image (issue 14)")
set(RTHS_TARGET_MODE_BAND_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-mode-band-22hz.json
    CACHE FILEPATH "The RTHS test compiled into the split adaptive stage's image (issue 14)")
set(RTHS_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(GLOB RTHS_EXAMPLE_RIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/rigs/*.json)
file(GLOB RTHS_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)
set(RTHS_LINKER_SCRIPT ${PROJECT_SOURCE_DIR}/linker/qemu-virt-a53.ld)
# The board as a module (cmake/rths_module.cmake): besides what the Cortex-M board's module
# gives (specimen, tick, core), the calibration pages and their flash store, the XCP slave and
# the CAN driver (CTU CAN FD); nothing else, no repository root.
rths_module(rths_board_qemu_virt_a53 DIRECTORIES bsp/qemu-virt-a53 NO_SOURCES
            LINKS rths_board_mps2_an386 rths_calibration rths_xcp rths_driver_can)
# The byte loops of memcpy and friends must not be turned back into calls to themselves.
set_source_files_properties(freestanding_runtime.cpp PROPERTIES COMPILE_OPTIONS "-fno-builtin;-fno-tree-loop-distribute-patterns")

# One image per exported test: the same code, the test's data (`rths export-target`).
function(rths_a53_image target output_name test_file)
  set(data ${RTHS_GENERATED_DIR}/${output_name}_test_data.cpp)
  add_custom_command(
    OUTPUT ${data}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RTHS_GENERATED_DIR}
    COMMAND ${RTHS_HOST_RTHS} export-target ${test_file} ${data}
    DEPENDS ${RTHS_HOST_RTHS} ${test_file} ${RTHS_EXAMPLE_RIGS} ${RTHS_EXAMPLE_DESIGNS}
    COMMENT "Exporting ${test_file} for the A53 image"
    VERBATIM)
  # The run report and the console formats are the Cortex-M images' (board-independent code in
  # bsp/mps2-an386/); the semihosting calls are this board's own (AArch64).
  add_executable(${target}
    start.S startup.cpp main.cpp pci_ecam.cpp semihosting_a64.cpp freestanding_runtime.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/run_report.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp
    ${data})
  target_link_libraries(${target} PRIVATE rths_board_qemu_virt_a53)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} SUFFIX .elf LINK_DEPENDS ${RTHS_LINKER_SCRIPT})
  target_link_options(${target} PRIVATE -T${RTHS_LINKER_SCRIPT}
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${output_name}.map -Wl,--print-memory-usage)
endfunction()
rths_a53_image(rths_qemu_virt_a53 rths-qemu-virt-a53 ${RTHS_TARGET_TEST_FILE})
# The thesis's worst case with the adaptive amplitude and lead stage (issue 14).
rths_a53_image(rths_qemu_virt_a53_adaptive rths-qemu-virt-a53-adaptive ${RTHS_TARGET_ADAPTIVE_TEST_FILE})
# The split adaptive stage at 22 Hz.
rths_a53_image(rths_qemu_virt_a53_mode_band rths-qemu-virt-a53-mode-band ${RTHS_TARGET_MODE_BAND_TEST_FILE})
