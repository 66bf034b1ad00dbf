# The dependency rules bite (label "architecture", issue 18): one #include, compiled with a
# module's own flags from the build's compile_commands.json (cmake/rths_module.cmake), is
# refused when the rules forbid it and compiles when they allow it. The refused cases are the
# arrows that must not exist (the back-edges removed in issue 18 among them); the allowed ones
# show the same flags do compile, so a refusal is the rule's and not a broken command.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(RTHS_INCLUDE_RULE_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/include_rule_check.py)
set(RTHS_COMPILE_COMMANDS ${CMAKE_BINARY_DIR}/compile_commands.json)

# rths_include_rule(NAME MODULE HEADER refused|allowed)
function(rths_include_rule name module header expected)
  add_test(NAME architecture_${name}
           COMMAND Python3::Interpreter ${RTHS_INCLUDE_RULE_CHECK} ${RTHS_COMPILE_COMMANDS} ${module} ${header} ${expected})
  set_tests_properties(architecture_${name} PROPERTIES LABELS architecture)
endfunction()

# Forbidden: a lower layer including a higher one, a sibling it does not link, tests, host tools.
rths_include_rule(core_refuses_safety rths_core firmware/safety/safety_causes.hpp refused)
rths_include_rule(adc_driver_refuses_firmware rths_driver_adc firmware/core/real.hpp refused)
rths_include_rule(dac_driver_refuses_scaling rths_driver_dac firmware/io/dac_scaling.hpp refused)
rths_include_rule(signal_refuses_tick rths_signal firmware/tick/control_tick.hpp refused)
rths_include_rule(substructure_refuses_signal rths_substructure firmware/signal/biquad_cascade.hpp refused)
rths_include_rule(safety_refuses_rig_configuration rths_safety firmware/tick/rig_configuration.hpp refused)
rths_include_rule(calibration_refuses_xcp rths_calibration firmware/xcp/xcp_slave.hpp refused)
rths_include_rule(xcp_refuses_tick rths_xcp firmware/tick/control_tick.hpp refused)
rths_include_rule(tick_refuses_tests rths_tick tests/safety/fault_board.hpp refused)
rths_include_rule(tick_refuses_board rths_tick bsp/specimen/emulated_rig.hpp refused)
rths_include_rule(specimen_refuses_host_tools rths_specimen host-tools/config/test_file.hpp refused)
rths_include_rule(host_board_refuses_host_tools rths_host_emu host-tools/design/coefficient_image_file.hpp refused)

# Allowed: the arrows the rules draw.
rths_include_rule(tick_includes_safety rths_tick firmware/safety/safety_supervisor.hpp allowed)
rths_include_rule(tick_includes_io rths_tick firmware/io/dac_scaling.hpp allowed)
rths_include_rule(safety_includes_adc_frames rths_safety drivers/adc/adc_frame.hpp allowed)
rths_include_rule(xcp_includes_calibration rths_xcp firmware/calibration/calibration_pages.hpp allowed)
rths_include_rule(host_board_includes_tick rths_host_emu firmware/tick/control_tick.hpp allowed)

# The checker itself can fail: the same cases with the opposite expectation must fail.
rths_include_rule(checker_fails_a_wrong_refusal rths_tick firmware/safety/safety_supervisor.hpp refused)
rths_include_rule(checker_fails_a_wrong_allowance rths_signal firmware/tick/control_tick.hpp allowed)
set_tests_properties(architecture_checker_fails_a_wrong_refusal architecture_checker_fails_a_wrong_allowance
                     PROPERTIES WILL_FAIL TRUE)

# The board contract (firmware/tick/board_contract.hpp) is the compiler's: a board without
# read_interlock_inputs() stops the build at the tick with the contract's message, and the
# template board, which meets it, builds and runs the tick.
add_test(NAME architecture_board_contract_refuses_a_board_without_interlocks
         COMMAND Python3::Interpreter ${RTHS_INCLUDE_RULE_CHECK} ${RTHS_COMPILE_COMMANDS} rths_board_template
                 @${CMAKE_CURRENT_SOURCE_DIR}/board_without_interlocks.cpp refused
                 "board contract: the board must provide InterlockInputs read_interlock_inputs()")
set_tests_properties(architecture_board_contract_refuses_a_board_without_interlocks PROPERTIES LABELS architecture)
add_test(NAME template_board_runs_the_tick COMMAND rths_template_board)
set_tests_properties(template_board_runs_the_tick PROPERTIES LABELS architecture)

# The picture in docs/architecture.md is the CMake graph's (cmake --graphviz), not a drawing.
add_test(NAME architecture_picture_is_current
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/graphviz
                 -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/picture_is_current.cmake)
# A configure of the project without its tests: about 15 s on an idle machine, minutes under load.
set_tests_properties(architecture_picture_is_current PROPERTIES LABELS architecture TIMEOUT 900)
