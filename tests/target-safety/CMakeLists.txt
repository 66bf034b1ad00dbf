# Target safety tests (label "target"): the fault scenarios of tests/safety/ on the QEMU image
# rths-safety-scenarios.elf (bsp/mps2-an386/safety-scenarios/), compared with the same report
# computed on the host from the same exported test (so the same bits go in). The image is built by tests/target's target_image_build (it builds every
# image of <host build>/mps2-an386), so these tests require its fixture.
set(RTHS_SAFETY_IMAGE ${CMAKE_BINARY_DIR}/mps2-an386/bsp/mps2-an386/safety-scenarios/rths-safety-scenarios.elf)
set(RTHS_SAFETY_RUN_DIR ${CMAKE_CURRENT_BINARY_DIR}/run)

# The same test file as the image's (bsp/mps2-an386/safety-scenarios/CMakeLists.txt), exported the same way.
set(RTHS_SAFETY_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json)  # as bsp/mps2-an386/safety-scenarios
set(RTHS_SAFETY_HOST_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated/target_test_data.cpp)
file(GLOB RTHS_SAFETY_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)
file(GLOB RTHS_SAFETY_EXAMPLE_RIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/rigs/*.json)
add_custom_command(
  OUTPUT ${RTHS_SAFETY_HOST_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND $<TARGET_FILE:rths> export-target ${RTHS_SAFETY_TEST_FILE} ${RTHS_SAFETY_HOST_GENERATED}
  DEPENDS rths ${RTHS_SAFETY_TEST_FILE} ${RTHS_SAFETY_EXAMPLE_RIGS} ${RTHS_SAFETY_EXAMPLE_DESIGNS}
  COMMENT "Exporting ${RTHS_SAFETY_TEST_FILE} for the host's safety-scenario report"
  VERBATIM)
add_executable(host_scenario_report
  host_scenario_report.cpp
  ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp
  ${RTHS_SAFETY_HOST_GENERATED})
target_include_directories(host_scenario_report PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(host_scenario_report PRIVATE rths_specimen rths_firmware)

add_test(NAME target_safety_qemu_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_safety_image.sh ${RTHS_SAFETY_IMAGE} $<TARGET_FILE:host_scenario_report>
                 ${RTHS_SAFETY_RUN_DIR})
set_tests_properties(target_safety_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                     FIXTURES_SETUP rths_target_safety_run TIMEOUT 170)
add_test(NAME target_safety_agrees_with_host
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh agree ${RTHS_SAFETY_RUN_DIR})
add_test(NAME target_safety_scenarios_pass
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh pass ${RTHS_SAFETY_RUN_DIR})
add_test(NAME target_safety_checks_can_fail
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checker_self_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh
                 ${RTHS_SAFETY_RUN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/checker-self-test)
set_tests_properties(target_safety_agrees_with_host target_safety_scenarios_pass target_safety_checks_can_fail PROPERTIES LABELS target
                     FIXTURES_REQUIRED rths_target_safety_run)
