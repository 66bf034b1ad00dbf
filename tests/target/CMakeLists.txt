# Target tests (label "target"): the QEMU mps2-an386 image, run from the host build.
#
# target_image_build configures and builds the image in <host build>/mps2-an386 (the same
# directory and options as the mps2-an386 preset when the host build is build/), after the
# host build has produced bin/rths, which exports the test into the image. target_qemu_run
# runs the image under QEMU and `rths run` on the host, once; the checks read their outputs.
set(RTHS_TARGET_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR})
set(RTHS_TARGET_BUILD_DIR ${CMAKE_BINARY_DIR}/mps2-an386)
set(RTHS_TARGET_IMAGE ${RTHS_TARGET_BUILD_DIR}/bsp/mps2-an386/rths-mps2-an386.elf)
set(RTHS_TARGET_RUN_DIR ${CMAKE_CURRENT_BINARY_DIR}/run)
set(RTHS_TARGET_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json)  # H-infinity
set(RTHS_TARGET_Q31_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz-q31.json)  # the same, Q31

add_test(NAME target_image_build
         COMMAND ${RTHS_TARGET_SCRIPTS}/build_target_image.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${RTHS_TARGET_TEST_FILE}
                 ${RTHS_TARGET_Q31_TEST_FILE})
set_tests_properties(target_image_build PROPERTIES LABELS target FIXTURES_SETUP rths_target_image TIMEOUT 600)

add_test(NAME target_qemu_run
         COMMAND ${RTHS_TARGET_SCRIPTS}/run_target_image.sh ${RTHS_TARGET_IMAGE} $<TARGET_FILE:rths>
                 ${RTHS_TARGET_TEST_FILE} ${RTHS_TARGET_RUN_DIR})
set_tests_properties(target_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                     FIXTURES_SETUP rths_target_run TIMEOUT 180)

add_test(NAME target_agrees_with_host
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_host_agreement.sh ${RTHS_TARGET_RUN_DIR})
set_tests_properties(target_agrees_with_host PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run)

# Worst-tick budgets, percent of the 976.6 us period at the AN386's 25 MHz (docs/target.md,
# "Instructions per tick"): the M4F in software double must fit (measured 91 %); the lab's
# choices, the M7 (7 %) and the M4F with the Q31 controller (34 %), and the float build (9 %)
# are held well inside it.
add_test(NAME target_timer_driven
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_timer_driven.sh ${RTHS_TARGET_RUN_DIR} 100)
set_tests_properties(target_timer_driven PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run)

add_test(NAME target_image_names_its_build
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_image_identity.sh $<TARGET_FILE:rths>
                 ${RTHS_TARGET_BUILD_DIR}/bsp/mps2-an386/rths-mps2-an386.bin)
set_tests_properties(target_image_names_its_build PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image)

add_test(NAME target_no_heap_and_size
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_image_symbols.sh ${RTHS_TARGET_IMAGE})
set_tests_properties(target_no_heap_and_size PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image)

add_test(NAME target_flash_through_gdb
         COMMAND ${RTHS_TARGET_SCRIPTS}/flash_through_gdb.sh ${RTHS_TARGET_IMAGE}
                 ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/flash_image.sh ${RTHS_TARGET_RUN_DIR})
set_tests_properties(target_flash_through_gdb PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run TIMEOUT 400
                     RUN_SERIAL ON)

# The variants of issue 8 (bsp/mps2-an386/CMakeLists.txt): the Cortex-M7 with a
# double-precision FPU must agree with the host bit for bit like the M4F image; the M4F with
# rths::real = float, and the M4F with the Q31 controller, must stay within stated tolerances
# of the host's double run (check_within_tolerance.sh).
set(RTHS_TARGET_IMAGE_DIR ${RTHS_TARGET_BUILD_DIR}/bsp/mps2-an386)
# Tolerances of the float and Q31 images against the host's double run, relative: peaks
# (desired and measured displacement, force, command), rms tracking error, peak tracking error.
# Any arithmetic that is not bit-exact makes the ADC and DAC round some samples to the next
# code (LSBs: ADC 1.5e-5 in, DAC 6.1e-5 in), and the controller's high-frequency gain passes a
# code on: so the peaks, single samples, differ by about a DAC code whatever the precision.
# Measured on the H-infinity worst case (docs/target.md): peaks within 3.3e-4 (float) and
# 2.4e-3 (Q31: the peak command, 8.6e-5 in = 1.4 DAC codes); rms tracking error 3.1e-5 and
# 1.8e-4; peak tracking error 1.21e-2 and 9.3e-3. Tolerances: peaks 5e-3 (3 DAC codes of the
# 0.036 in peak command), rms 1e-3, peak tracking error 3e-2 (3.5e-5 in of a 0.0012 in error, a
# third of the emulated LVDT's 1e-4 in rms noise).
set(RTHS_TOLERANCES 5e-3 1e-3 3e-2)
# One exported test run on an image and the checks that read it: target_<case>_qemu_run runs the
# image under QEMU (`machine`, or the script's default mps2-an386 when empty) and `rths run` on
# the host; target_<case>_agrees_with_host compares them bit for bit; target_<case>_timer_driven
# checks the ticks' grid and the worst tick against `budget` percent of the period ("none": the
# grid only).
function(rths_target_run case image test_file machine budget)
  add_test(NAME target_${case}_qemu_run
           COMMAND ${RTHS_TARGET_SCRIPTS}/run_target_image.sh ${RTHS_TARGET_IMAGE_DIR}/${image} $<TARGET_FILE:rths>
                   ${test_file} ${RTHS_TARGET_RUN_DIR}-${case} ${machine})
  set_tests_properties(target_${case}_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                       FIXTURES_SETUP rths_target_run_${case} TIMEOUT 180)
  add_test(NAME target_${case}_agrees_with_host
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_host_agreement.sh ${RTHS_TARGET_RUN_DIR}-${case})
  add_test(NAME target_${case}_timer_driven
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_timer_driven.sh ${RTHS_TARGET_RUN_DIR}-${case} ${budget})
  set_tests_properties(target_${case}_agrees_with_host target_${case}_timer_driven PROPERTIES LABELS target
                       FIXTURES_REQUIRED rths_target_run_${case})
endfunction()

rths_target_run(an500 rths-mps2-an500.elf ${RTHS_TARGET_TEST_FILE} mps2-an500 15)

add_test(NAME target_float_qemu_run
         COMMAND ${RTHS_TARGET_SCRIPTS}/run_target_image.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-float.elf $<TARGET_FILE:rths>
                 ${RTHS_TARGET_TEST_FILE} ${RTHS_TARGET_RUN_DIR}-float)
set_tests_properties(target_float_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                     FIXTURES_SETUP rths_target_run_float TIMEOUT 180)
add_test(NAME target_float_within_tolerance
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_within_tolerance.sh ${RTHS_TARGET_RUN_DIR}-float float ${RTHS_TOLERANCES})
add_test(NAME target_float_timer_driven
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_timer_driven.sh ${RTHS_TARGET_RUN_DIR}-float 15)
set_tests_properties(target_float_within_tolerance target_float_timer_driven PROPERTIES LABELS target
                     FIXTURES_REQUIRED rths_target_run_float)

# The Q31 controller and filter (RTHS_CONTROLLER_IS_Q31, the rest of the tick in double), on
# the same test with controller_arithmetic q31: the host emulation runs the same Q31 code, so
# image and host must agree bit for bit; against the double run (the test file without q31)
# the image must stay within the tolerances above.
add_test(NAME target_q31_qemu_run
         COMMAND ${RTHS_TARGET_SCRIPTS}/run_target_image.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf $<TARGET_FILE:rths>
                 ${RTHS_TARGET_Q31_TEST_FILE} ${RTHS_TARGET_RUN_DIR}-q31)
set_tests_properties(target_q31_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                     FIXTURES_SETUP rths_target_run_q31 TIMEOUT 180)
add_test(NAME target_q31_agrees_with_host
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_host_agreement.sh ${RTHS_TARGET_RUN_DIR}-q31)
add_test(NAME target_q31_within_tolerance_of_double
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_within_tolerance.sh ${RTHS_TARGET_RUN_DIR}-q31 Q31 ${RTHS_TOLERANCES}
                 ${RTHS_TARGET_RUN_DIR}/host.txt)
set_tests_properties(target_q31_agrees_with_host target_q31_within_tolerance_of_double PROPERTIES LABELS target
                     FIXTURES_REQUIRED "rths_target_run_q31;rths_target_run")
add_test(NAME target_q31_no_heap_and_size
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_image_symbols.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf)
set_tests_properties(target_q31_no_heap_and_size PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image)
add_test(NAME target_q31_timer_driven
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_timer_driven.sh ${RTHS_TARGET_RUN_DIR}-q31 50)
set_tests_properties(target_q31_timer_driven PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_q31)

# The board's tick watchdog in the image (the same faults as tests/safety/tick_watchdog_test.cpp
# on the host): a tick that outlasts its period trips tick_overrun at the next tick, a timer
# stalled for 3 periods trips missed_ticks, a tick at 90 % of the period trips nothing; the DAC
# holds from the trip on. Short runs (2 200 to 2 700 ticks) of the shipped image.
foreach(fault IN ITEMS "overrun;tick_overrun;2001;long-tick=2000:120;ticks=2200"
                       "stall;missed_ticks;2500;stall=2500:3;ticks=2700"
                       "inside;none;0;long-tick=2000:90;ticks=2200")
  list(POP_FRONT fault name)
  add_test(NAME target_watchdog_${name}
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_watchdog_trip.sh ${RTHS_TARGET_IMAGE}
                   ${CMAKE_CURRENT_BINARY_DIR}/watchdog-${name} mps2-an386 ${fault})
  set_tests_properties(target_watchdog_${name} PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image TIMEOUT 150)
endforeach()

# The thesis's worst case on a 4096 Hz rig (rig file, H-infinity design and structure at 4096
# Hz; the first 15 s, what the tick's 64 Ki-sample ground-motion buffer holds at this rate):
# the image, whose tick timer takes the rate from the exported configuration, agrees with the
# host bit for bit, and its ticks start on the 4096 Hz grid.
set(RTHS_TARGET_4096_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz-4096.json)
# The M4F in software double needs more than a 4096 Hz period at 25 MHz (it is here for the
# rate, not the budget): the grid and the interrupts are checked, the time budget is not.
rths_target_run(4096 rths-mps2-an386-4096.elf ${RTHS_TARGET_4096_TEST_FILE} "" none)

# The adaptive amplitude and lead stage (issue 14) on the M4F in software double: the image
# agrees with the host bit for bit (the stage's steps included), and its worst tick must fit the
# period (the stage's cost is the difference to target_timer_driven's share: docs/target.md).
set(RTHS_TARGET_ADAPTIVE_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-adaptive-5hz.json)
rths_target_run(adaptive rths-mps2-an386-adaptive.elf ${RTHS_TARGET_ADAPTIVE_TEST_FILE} "" 100)
# The split stage (kFlagAdaptiveModeBand) at 22 Hz: bit for bit with the host, the worst tick
# inside the period (its cost over target_adaptive_timer_driven's: docs/target.md).
set(RTHS_TARGET_MODE_BAND_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/thesis-mode-band-22hz.json)
rths_target_run(mode_band rths-mps2-an386-mode-band.elf ${RTHS_TARGET_MODE_BAND_TEST_FILE} "" 100)

# The example lab test (3-storey SI frame, first storey physical, CSI actuator, 4096 Hz): the M4F
# image agrees with the host bit for bit. The M7 images of it and of the 10-DOF frame give the
# instructions per tick of the README (the M7 at 216 MHz: check_timer_driven prints the share).
set(RTHS_TARGET_FRAME_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/frame-3storey-si-4096.json)
set(RTHS_TARGET_FRAME10_TEST_FILE ${PROJECT_SOURCE_DIR}/examples/tests/frame-10storey-si-4096.json)
foreach(case frame an500-frame an500-frame10)
  if(case STREQUAL frame)
    set(image rths-mps2-an386-frame.elf)
    set(machine mps2-an386)
    set(test_file ${RTHS_TARGET_FRAME_TEST_FILE})
  else()
    set(image rths-mps2-${case}.elf)
    set(machine mps2-an500)
    set(test_file ${RTHS_TARGET_FRAME_TEST_FILE})
    if(case STREQUAL an500-frame10)
      set(test_file ${RTHS_TARGET_FRAME10_TEST_FILE})
    endif()
  endif()
  rths_target_run(${case} ${image} ${test_file} ${machine} none)
endforeach()

# The image's portable pieces, on the host: the printf-free decimal formatting that the
# summary comparison relies on, and the fractional tick period.
add_executable(target_unit_tests
  decimal_format_test.cpp
  fractional_period_test.cpp
  spsc_ring_test.cpp
  image_arguments_test.cpp
  scripted_xcp_master_test.cpp
  crc32_table_test.cpp
  ${PROJECT_SOURCE_DIR}/bsp/rtos/scripted_xcp_master.cpp
  ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp)
target_include_directories(target_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(target_unit_tests PRIVATE rths_host_tools GTest::gtest_main Threads::Threads)
target_compile_definitions(target_unit_tests PRIVATE RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(target_unit_tests TEST_PREFIX "target." PROPERTIES LABELS target)

add_test(NAME target_checks_can_fail
         COMMAND ${RTHS_TARGET_SCRIPTS}/checker_self_test.sh ${RTHS_TARGET_SCRIPTS} ${RTHS_TARGET_RUN_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/checker-self-test ${RTHS_TARGET_IMAGE}
                 ${RTHS_TARGET_BUILD_DIR}/firmware/CMakeFiles
                 ${RTHS_TARGET_BUILD_DIR}/bsp/specimen/CMakeFiles/rths_specimen.dir
                 ${RTHS_TARGET_IMAGE_DIR}/CMakeFiles/rths_mps2_an386.dir)
set_tests_properties(target_checks_can_fail PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run)

add_test(NAME target_fault_handler
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_fault_handler.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an500.elf
                 ${CMAKE_CURRENT_BINARY_DIR}/fault)
set_tests_properties(target_fault_handler PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image)

# Worst-case stack from the compiler's frame sizes and call graphs, checked against the painted
# depths the runs measured.
add_test(NAME target_static_stack_depth
         COMMAND ${RTHS_TARGET_SCRIPTS}/static_stack_depth.sh ${RTHS_TARGET_IMAGE} ${RTHS_TARGET_RUN_DIR}
                 ${RTHS_TARGET_BUILD_DIR}/firmware/CMakeFiles
                 ${RTHS_TARGET_BUILD_DIR}/bsp/specimen/CMakeFiles/rths_specimen.dir
                 ${RTHS_TARGET_IMAGE_DIR}/CMakeFiles/rths_mps2_an386.dir)
set_tests_properties(target_static_stack_depth PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run)
add_test(NAME target_an500_static_stack_depth
         COMMAND ${RTHS_TARGET_SCRIPTS}/static_stack_depth.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an500.elf
                 ${RTHS_TARGET_RUN_DIR}-an500 ${RTHS_TARGET_IMAGE_DIR}/CMakeFiles/rths_mps2_an500.dir)
set_tests_properties(target_an500_static_stack_depth PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_an500)
add_test(NAME target_q31_static_stack_depth
         COMMAND ${RTHS_TARGET_SCRIPTS}/static_stack_depth.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf
                 ${RTHS_TARGET_RUN_DIR}-q31 ${RTHS_TARGET_IMAGE_DIR}/CMakeFiles/rths_mps2_an386_q31.dir)
set_tests_properties(target_q31_static_stack_depth PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_q31)

# An image refuses at boot a test exported for the other controller arithmetic (both ways).
add_test(NAME target_refuses_other_arithmetic
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_arithmetic_refusal.sh ${RTHS_TARGET_IMAGE} $<TARGET_FILE:rths>
                 ${CMAKE_CURRENT_BINARY_DIR}/other-arithmetic)
add_test(NAME target_q31_refuses_other_arithmetic
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_arithmetic_refusal.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf
                 $<TARGET_FILE:rths> ${CMAKE_CURRENT_BINARY_DIR}/other-arithmetic-q31)
set_tests_properties(target_refuses_other_arithmetic target_q31_refuses_other_arithmetic PROPERTIES LABELS target
                     FIXTURES_REQUIRED rths_target_image TIMEOUT 120)

# One tick of the Q31 image single-stepped through the GDB stub: instructions per function
# (printed), and its total inside the timer's measured range (about 30 s).
add_test(NAME target_q31_tick_profile
         COMMAND ${RTHS_TARGET_SCRIPTS}/check_tick_profile.sh ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/profile_tick.sh
                 ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf ${RTHS_TARGET_RUN_DIR}-q31 ${CMAKE_CURRENT_BINARY_DIR}/profile-q31)
set_tests_properties(target_q31_tick_profile PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_q31 TIMEOUT 300)

# The FreeRTOS images (issue 15; docs/target.md, "FreeRTOS images"). Their cores never sleep
# (the tasks keep every cycle busy), so QEMU must execute every instruction of the run's
# virtual time: they run at -icount shift=4 (16 ns an instruction, a 62.5 MIPS core, about
# 2.5 instructions per 25 MHz count) instead of shift=0 (1 GIPS), which keeps the 48 s test at
# 3 G instructions. The history does not depend on the shift (the tick's work fits its period
# either way; the watchdog would trip otherwise, and the check requires it did not).
set(RTHS_RTOS_ICOUNT_SHIFT 4)
# Tick start jitter bound, in 25 MHz counts (40 ns): the tick's interrupt is never masked, so
# only the core's entry into it delays it (docs/target.md gives the measured values).
set(RTHS_RTOS_JITTER_BOUND_COUNTS 2)
foreach(variant IN ITEMS "q31;rths-mps2-an386-rtos-q31;mps2-an386;${RTHS_TARGET_Q31_TEST_FILE}"
                         "float;rths-mps2-an386-rtos-float;mps2-an386;${RTHS_TARGET_TEST_FILE}"
                         "an500;rths-mps2-an500-rtos;mps2-an500;${RTHS_TARGET_TEST_FILE}")
  list(GET variant 0 name)
  list(GET variant 1 image_name)
  list(GET variant 2 machine)
  list(GET variant 3 test_file)
  set(image ${RTHS_TARGET_IMAGE_DIR}/${image_name}.elf)
  set(run_dir ${RTHS_TARGET_RUN_DIR}-rtos-${name})
  add_test(NAME target_rtos_${name}_qemu_run
           COMMAND ${RTHS_TARGET_SCRIPTS}/run_target_image.sh ${image} $<TARGET_FILE:rths> ${test_file} ${run_dir} ${machine})
  set_tests_properties(target_rtos_${name}_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                       FIXTURES_SETUP rths_target_run_rtos_${name} TIMEOUT 180
                       ENVIRONMENT RTHS_QEMU_ICOUNT_SHIFT=${RTHS_RTOS_ICOUNT_SHIFT})
  add_test(NAME target_rtos_${name}_run
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_rtos_run.sh ${run_dir} ${RTHS_RTOS_ICOUNT_SHIFT} ${RTHS_RTOS_JITTER_BOUND_COUNTS}
                   ${RTHS_TARGET_IMAGE_DIR}/${image_name}.map)
  set_tests_properties(target_rtos_${name}_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_rtos_${name})
  # RAM budget 96 KiB: the tasks' stacks (16.5 KiB), the ring (3.5 KiB), the coefficient store's
  # two flash slots (8 KiB, RAM on this board) and the stress script's sets (8 KiB) come on top
  # of the bare-metal image's 35 KiB. The float image's ground-motion buffer is float.
  if(name STREQUAL "float")
    set(buffer_bytes 262144)
  else()
    set(buffer_bytes 524288)
  endif()
  add_test(NAME target_rtos_${name}_no_heap_and_size
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_image_symbols.sh ${image} 131072 98304 ${buffer_bytes})
  add_test(NAME target_rtos_${name}_tick_never_calls_the_kernel
           COMMAND python3 ${RTHS_TARGET_SCRIPTS}/rtos_image_facts.py isr-calls ${image} systick_handler)
  set_tests_properties(target_rtos_${name}_no_heap_and_size target_rtos_${name}_tick_never_calls_the_kernel
                       PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image)
endforeach()
# Same history as the host (Q31: the host's Q31 emulation; M7: the host's double) and as the
# bare-metal image of the same arithmetic.
add_test(NAME target_rtos_q31_agrees_with_host COMMAND ${RTHS_TARGET_SCRIPTS}/check_host_agreement.sh ${RTHS_TARGET_RUN_DIR}-rtos-q31)
add_test(NAME target_rtos_an500_agrees_with_host COMMAND ${RTHS_TARGET_SCRIPTS}/check_host_agreement.sh ${RTHS_TARGET_RUN_DIR}-rtos-an500)
set_tests_properties(target_rtos_q31_agrees_with_host PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_rtos_q31)
set_tests_properties(target_rtos_an500_agrees_with_host PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_run_rtos_an500)
foreach(pair IN ITEMS "q31;-q31" "float;-float" "an500;-an500")
  list(GET pair 0 name)
  list(GET pair 1 bare_suffix)
  add_test(NAME target_rtos_${name}_same_history_as_bare_metal
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_same_history.sh ${RTHS_TARGET_RUN_DIR}-rtos-${name}/target.txt
                   ${RTHS_TARGET_RUN_DIR}${bare_suffix}/target.txt)
  set_tests_properties(target_rtos_${name}_same_history_as_bare_metal PROPERTIES LABELS target
                       FIXTURES_REQUIRED "rths_target_run_rtos_${name};rths_target_run_${name}")
endforeach()
# The stress test: the communication task activates sets over and over while the tick runs
# (3 072 ticks), malformed and oversized frames between. On the M7 image, the lab's board: on
# the M4F Q31 image one activation tick takes about 325 000 instructions (the Q31 controller
# configured from the set in software double), more than a period at this shift, and the
# watchdog trips tick_overrun (docs/target.md).
add_test(NAME target_rtos_an500_stress
         COMMAND sh -c "\"$0\" \"$1\" \"$2\" mps2-an500 stress ticks=3072 && \"$3\" \"$2\" ${RTHS_RTOS_ICOUNT_SHIFT} ${RTHS_RTOS_JITTER_BOUND_COUNTS} \"$4\" stress"
                 ${RTHS_TARGET_SCRIPTS}/run_qemu.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an500-rtos.elf ${CMAKE_CURRENT_BINARY_DIR}/rtos-an500-stress
                 ${RTHS_TARGET_SCRIPTS}/check_rtos_run.sh ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an500-rtos.map)
set_tests_properties(target_rtos_an500_stress PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image TIMEOUT 180
                     ENVIRONMENT RTHS_QEMU_ICOUNT_SHIFT=${RTHS_RTOS_ICOUNT_SHIFT})
set(RTHS_RTOS_Q31_IMAGE ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-rtos-q31.elf)
# An operator command through the tasks: the far end asks for hold once tick 2000 has run; the
# supervisor task hands it to the tick, which ends the run in hold (not tripped).
add_test(NAME target_rtos_q31_operator_hold
         COMMAND sh -c "\"$0\" \"$1\" \"$2\" mps2-an386 hold=2000 ticks=2500 && grep -qx 'target: safety_state=hold' \"$2/target.txt\" && grep -qx 'target: trip_cause=none' \"$2/target.txt\""
                 ${RTHS_TARGET_SCRIPTS}/run_qemu.sh ${RTHS_RTOS_Q31_IMAGE} ${CMAKE_CURRENT_BINARY_DIR}/rtos-operator-hold)
set_tests_properties(target_rtos_q31_operator_hold PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image TIMEOUT 120
                     ENVIRONMENT RTHS_QEMU_ICOUNT_SHIFT=${RTHS_RTOS_ICOUNT_SHIFT})
foreach(fault IN ITEMS "overrun;tick_overrun;2001;long-tick=2000:120;ticks=2200"
                       "stall;missed_ticks;2500;stall=2500:3;ticks=2700")
  list(POP_FRONT fault name)
  add_test(NAME target_rtos_q31_watchdog_${name}
           COMMAND ${RTHS_TARGET_SCRIPTS}/check_watchdog_trip.sh ${RTHS_RTOS_Q31_IMAGE}
                   ${CMAKE_CURRENT_BINARY_DIR}/rtos-watchdog-${name} mps2-an386 ${fault})
  set_tests_properties(target_rtos_q31_watchdog_${name} PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                       TIMEOUT 150 ENVIRONMENT RTHS_QEMU_ICOUNT_SHIFT=${RTHS_RTOS_ICOUNT_SHIFT})
endforeach()
# The RTOS checks above reject doctored inputs (a torn set, a ring overflow, a lost record,
# jitter over the bound, an oversized frame not refused, an unexpected response, a task stack
# over budget, a watchdog overrun, a run without activations checked as stress, another
# history, a reachable kernel function, a handler that is not the tick's).
add_test(NAME target_rtos_checks_can_fail
         COMMAND ${RTHS_TARGET_SCRIPTS}/rtos_checker_self_test.sh ${RTHS_TARGET_SCRIPTS} ${RTHS_TARGET_RUN_DIR}-rtos-q31
                 ${RTHS_TARGET_RUN_DIR}-q31 ${CMAKE_CURRENT_BINARY_DIR}/rtos-checker-self-test
                 ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-rtos-q31.map ${RTHS_TARGET_IMAGE_DIR}/rths-mps2-an386-q31.elf
                 ${RTHS_RTOS_Q31_IMAGE})
set_tests_properties(target_rtos_checks_can_fail PROPERTIES LABELS target
                     FIXTURES_REQUIRED "rths_target_run_rtos_q31;rths_target_run_q31")
