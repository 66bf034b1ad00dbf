# rths-safety-scenarios.elf: the fault scenarios of tests/safety/ run on the Cortex-M4F itself
# (issue 7: "the same interlock tests pass on the target image under QEMU"). Included from
# bsp/mps2-an386/CMakeLists.txt, whose startup, semihosting console, linker script and sealing
# (rths_finish_image) it reuses; the RTHS test is baked in by `rths export-target` like the
# main image's. Two images, one per controller the host suite tests/safety runs: the lab's
# H-infinity design (examples/tests/thesis-worst-case-5hz.json, rths-safety-scenarios.elf) and
# the linear inverse compensation (examples/tests/thesis-linear-inverse-5hz.json,
# rths-safety-scenarios-linear-inverse.elf); docs/target-safety.md. tests/target-safety/ runs
# both and uses the same files.
# The test names its controller design file: a changed design is a changed image.
file(GLOB RTHS_SAFETY_EXAMPLE_DESIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/designs/*.json)

function(rths_safety_scenario_image target output_name test_file generated_dir)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/${generated_dir}/target_test_data.cpp)
  add_custom_command(
    OUTPUT ${generated}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/${generated_dir}
    COMMAND ${RTHS_HOST_RTHS} export-target ${test_file} ${generated}
    DEPENDS ${RTHS_HOST_RTHS} ${test_file} ${RTHS_EXAMPLE_RIGS} ${RTHS_SAFETY_EXAMPLE_DESIGNS}
    COMMENT "Exporting ${test_file} for ${output_name}"
    VERBATIM)
  add_executable(${target}
    main.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/startup.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/semihosting.cpp
    ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp
    ${generated})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE rths_specimen rths_firmware rths_drivers)
  rths_finish_image(${target} ${output_name})
endfunction()

rths_safety_scenario_image(rths_safety_scenarios rths-safety-scenarios
                           ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json generated)
rths_safety_scenario_image(rths_safety_scenarios_linear_inverse rths-safety-scenarios-linear-inverse
                           ${PROJECT_SOURCE_DIR}/examples/tests/thesis-linear-inverse-5hz.json generated-linear-inverse)
