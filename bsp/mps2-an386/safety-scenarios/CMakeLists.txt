# rths-safety-scenarios.elf: the fault scenarios of tests/safety/ run on the Cortex-M4F itself
# (issue 7: "the same interlock tests pass on the target image under QEMU"). Included from
# ../CMakeLists.txt, whose startup, semihosting console, linker script and sealing
# (rths_finish_image) it reuses; the RTHS test is baked in by `rths export-target` like the
# main image's, from examples/tests/thesis-worst-case-5hz.json (the lab's H-infinity design; the
# host suite tests/safety runs the scenarios with it and with the linear inverse compensation,
# docs/target-safety.md). tests/target-safety/ runs it and uses the same file.
set(RTHS_SAFETY_SCENARIO_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json)
# The test names its controller design file: a changed design is a changed image.
file(GLOB RTHS_SAFETY_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)
set(RTHS_SAFETY_GENERATED_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/target_test_data.cpp)
add_custom_command(
  OUTPUT ${RTHS_SAFETY_GENERATED_SOURCE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${RTHS_HOST_RTHS} export-target ${RTHS_SAFETY_SCENARIO_TEST_FILE} ${RTHS_SAFETY_GENERATED_SOURCE}
  DEPENDS ${RTHS_HOST_RTHS} ${RTHS_SAFETY_SCENARIO_TEST_FILE} ${RTHS_EXAMPLE_RIGS} ${RTHS_SAFETY_EXAMPLE_DESIGNS}
  COMMENT "Exporting ${RTHS_SAFETY_SCENARIO_TEST_FILE} for the safety-scenario image"
  VERBATIM)

add_executable(rths_safety_scenarios
  main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../startup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../semihosting.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../decimal_format.cpp
  ${RTHS_SAFETY_GENERATED_SOURCE})
target_include_directories(rths_safety_scenarios PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rths_safety_scenarios PRIVATE rths_specimen rths_firmware rths_drivers)
rths_finish_image(rths_safety_scenarios rths-safety-scenarios)
