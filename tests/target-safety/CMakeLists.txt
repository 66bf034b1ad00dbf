# Target safety tests (label "target"): the fault scenarios of tests/safety/ on the QEMU images
# rths-safety-scenarios.elf (H-infinity) and rths-safety-scenarios-linear-inverse.elf
# (tests/target-safety/image/), each compared with the same report computed on the host
# from the same exported test (so the same bits go in). The images are built by tests/target's
# target_image_build (it builds every image of <host build>/mps2-an386), so these tests require
# its fixture.
set(RTHS_SAFETY_IMAGE_DIR ${CMAKE_BINARY_DIR}/mps2-an386/bsp/mps2-an386/safety-scenarios)
file(GLOB RTHS_SAFETY_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)
file(GLOB RTHS_SAFETY_EXAMPLE_RIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/rigs/*.json)

# One image and its host report: the same test file as the image's
# (tests/target-safety/image/CMakeLists.txt), exported the same way. Tests
# <prefix>_qemu_run, <prefix>_agrees_with_host, <prefix>_scenarios_pass.
# An optional fourth argument is the suffix of the run and generated directories and of the
# host report's name.
function(rths_target_safety_tests prefix image_name test_file)
  set(suffix "${ARGN}")
  set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/run${suffix})
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated${suffix}/target_test_data.cpp)
  add_custom_command(
    OUTPUT ${generated}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated${suffix}
    COMMAND $<TARGET_FILE:rths> export-target ${test_file} ${generated}
    DEPENDS rths ${test_file} ${RTHS_SAFETY_EXAMPLE_RIGS} ${RTHS_SAFETY_EXAMPLE_DESIGNS}
    COMMENT "Exporting ${test_file} for the host's safety-scenario report"
    VERBATIM)
  set(report host_scenario_report${suffix})
  string(REPLACE "-" "_" report ${report})
  add_executable(${report}
    host_scenario_report.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp
    ${generated})
  target_include_directories(${report} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${report} PRIVATE rths_specimen rths_firmware)

  add_test(NAME ${prefix}_qemu_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_safety_image.sh ${RTHS_SAFETY_IMAGE_DIR}/${image_name}.elf
                   $<TARGET_FILE:${report}> ${run_dir})
  set_tests_properties(${prefix}_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                       FIXTURES_SETUP ${prefix}_run TIMEOUT 170)
  add_test(NAME ${prefix}_agrees_with_host
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh agree ${run_dir})
  add_test(NAME ${prefix}_scenarios_pass
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh pass ${run_dir})
  set_tests_properties(${prefix}_agrees_with_host ${prefix}_scenarios_pass PROPERTIES LABELS target
                       FIXTURES_REQUIRED ${prefix}_run)
  set(RTHS_SAFETY_LAST_RUN_DIR ${run_dir} PARENT_SCOPE)
endfunction()

rths_target_safety_tests(target_safety rths-safety-scenarios ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json)
# The checker's own test, on the H-infinity run.
add_test(NAME target_safety_checks_can_fail
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checker_self_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_safety_report.sh
                 ${RTHS_SAFETY_LAST_RUN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/checker-self-test)
set_tests_properties(target_safety_checks_can_fail PROPERTIES LABELS target FIXTURES_REQUIRED target_safety_run)
rths_target_safety_tests(target_safety_linear_inverse rths-safety-scenarios-linear-inverse
                         ${PROJECT_SOURCE_DIR}/examples/tests/thesis-linear-inverse-5hz.json -linear-inverse)
