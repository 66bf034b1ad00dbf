# The Cortex-A53 board (label "target"): the bare-metal image of bsp/qemu-virt-a53/ on QEMU's
# virt machine with the CTU CAN FD card, built next to the host build (<host build>/qemu-virt-a53)
# after bin/rths exists, run once; the checks read its console. Issue 16.
set(RTHS_A53_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR})
set(RTHS_A53_IMAGE ${CMAKE_BINARY_DIR}/qemu-virt-a53/bsp/qemu-virt-a53/rths-qemu-virt-a53.elf)
set(RTHS_A53_RUN_DIR ${CMAKE_CURRENT_BINARY_DIR}/run)
set(RTHS_A53_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json)

add_test(NAME target_a53_image_build
         COMMAND ${RTHS_A53_SCRIPTS}/build_a53_image.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(target_a53_image_build PROPERTIES LABELS target FIXTURES_SETUP rths_a53_image TIMEOUT 600)

add_test(NAME target_a53_qemu_run
         COMMAND ${RTHS_A53_SCRIPTS}/run_a53_image.sh ${RTHS_A53_IMAGE} $<TARGET_FILE:rths> ${RTHS_A53_TEST_FILE} ${RTHS_A53_RUN_DIR})
set_tests_properties(target_a53_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_a53_image
                     FIXTURES_SETUP rths_a53_run TIMEOUT 180)

# Bit for bit with the host emulation (the same check as the Cortex-M images').
add_test(NAME target_a53_agrees_with_host
         COMMAND ${PROJECT_SOURCE_DIR}/tests/target/check_host_agreement.sh ${RTHS_A53_RUN_DIR})
add_test(NAME target_a53_board_bring_up
         COMMAND ${RTHS_A53_SCRIPTS}/check_a53_board.sh ${RTHS_A53_RUN_DIR})
set_tests_properties(target_a53_agrees_with_host target_a53_board_bring_up PROPERTIES LABELS target
                     FIXTURES_REQUIRED rths_a53_run)

# The adaptive amplitude and lead stage (issue 14) on the A53: bit for bit with the host.
set(RTHS_A53_ADAPTIVE_IMAGE ${CMAKE_BINARY_DIR}/qemu-virt-a53/bsp/qemu-virt-a53/rths-qemu-virt-a53-adaptive.elf)
set(RTHS_A53_ADAPTIVE_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-adaptive-5hz.json)
add_test(NAME target_a53_adaptive_qemu_run
         COMMAND ${RTHS_A53_SCRIPTS}/run_a53_image.sh ${RTHS_A53_ADAPTIVE_IMAGE} $<TARGET_FILE:rths> ${RTHS_A53_ADAPTIVE_TEST_FILE}
                 ${RTHS_A53_RUN_DIR}-adaptive)
set_tests_properties(target_a53_adaptive_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_a53_image
                     FIXTURES_SETUP rths_a53_run_adaptive TIMEOUT 180)
add_test(NAME target_a53_adaptive_agrees_with_host
         COMMAND ${PROJECT_SOURCE_DIR}/tests/target/check_host_agreement.sh ${RTHS_A53_RUN_DIR}-adaptive)
set_tests_properties(target_a53_adaptive_agrees_with_host PROPERTIES LABELS target FIXTURES_REQUIRED rths_a53_run_adaptive)

# The split adaptive stage (a pair for the band at the mode) at 22 Hz on the A53: bit for bit.
set(RTHS_A53_MODE_BAND_IMAGE ${CMAKE_BINARY_DIR}/qemu-virt-a53/bsp/qemu-virt-a53/rths-qemu-virt-a53-mode-band.elf)
set(RTHS_A53_MODE_BAND_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-mode-band-22hz.json)
add_test(NAME target_a53_mode_band_qemu_run
         COMMAND ${RTHS_A53_SCRIPTS}/run_a53_image.sh ${RTHS_A53_MODE_BAND_IMAGE} $<TARGET_FILE:rths> ${RTHS_A53_MODE_BAND_TEST_FILE}
                 ${RTHS_A53_RUN_DIR}-mode-band)
set_tests_properties(target_a53_mode_band_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_a53_image
                     FIXTURES_SETUP rths_a53_run_mode_band TIMEOUT 180)
add_test(NAME target_a53_mode_band_agrees_with_host
         COMMAND ${PROJECT_SOURCE_DIR}/tests/target/check_host_agreement.sh ${RTHS_A53_RUN_DIR}-mode-band)
set_tests_properties(target_a53_mode_band_agrees_with_host PROPERTIES LABELS target FIXTURES_REQUIRED rths_a53_run_mode_band)
