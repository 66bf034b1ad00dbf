# The A53 image's CAN scenarios (label "can"; issue 16): one User-Mode Linux boot runs QEMU with
# the bare-metal Cortex-A53 image (built by tests/target-a53's target_a53_image_build) bridged
# to vcan0, and the host tools upload into it (scenarios.sh); each scenario is a CTest test
# reading the guest's verdict (tests/can/uml/check_result.sh).
set(RTHS_CAN_A53_SESSION_DIR ${CMAKE_BINARY_DIR}/can-a53-session)
set(RTHS_CAN_A53_IMAGE ${CMAKE_BINARY_DIR}/qemu-virt-a53/bsp/qemu-virt-a53/rths-qemu-virt-a53.elf)
add_test(NAME can_a53_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_session.sh ${RTHS_CAN_A53_SESSION_DIR} $<TARGET_FILE:rths>
                 $<TARGET_FILE_DIR:can_fault_relay> ${PROJECT_SOURCE_DIR} ${RTHS_CAN_A53_IMAGE})
set_tests_properties(can_a53_session PROPERTIES LABELS can TIMEOUT 600 FIXTURES_SETUP can_a53
                     FIXTURES_REQUIRED rths_a53_image COST 220)  # COST: see tests/can/uml/uml_tests.cmake
foreach(scenario a53_classic_upload a53_fd_upload a53_status a53_relay_faults a53_power_cut a53_tick_jitter)
  add_test(NAME can_${scenario} COMMAND ${PROJECT_SOURCE_DIR}/tests/can/uml/check_result.sh ${RTHS_CAN_A53_SESSION_DIR} ${scenario})
  set_tests_properties(can_${scenario} PROPERTIES LABELS can FIXTURES_REQUIRED can_a53)
endforeach()
# Upload time and bus efficiency from the session's candump logs, computed on the host.
add_test(NAME can_a53_bus_time COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_bus_time.sh ${RTHS_CAN_A53_SESSION_DIR} $<TARGET_FILE:rths>)
set_tests_properties(can_a53_bus_time PROPERTIES LABELS can FIXTURES_REQUIRED can_a53)
