#!/bin/sh
# The FreeRTOS images' checks must be able to fail: each runs on a copy of a real, passing run
# doctored to break exactly the property it guards, and must reject it.
#   rtos_checker_self_test.sh SCRIPTS_DIR RTOS_RUN_DIR BARE_RUN_DIR WORK_DIR IMAGE.map BARE_IMAGE.elf RTOS_IMAGE.elf
# RTOS_RUN_DIR: target_rtos_q31_qemu_run's output; BARE_RUN_DIR: target_q31_qemu_run's.
set -eu
scripts=$1
run=$2
bare=$3
work=$4
map=$5
bare_image=$6
rtos_image=$7
shift_bits=4
bound=2
rm -rf "$work"
mkdir -p "$work"
failed=0
expect_rejected() {
  name=$1
  shift
  if "$@" >"$work/$name.log" 2>&1; then
    echo "FAIL: $name: the check accepted a broken input" >&2
    failed=1
  else
    echo "ok: $name rejected: $(grep -m1 -E 'FAIL|differ|isr-calls|kernel functions among them: \[|check_' "$work/$name.log" || true)"
  fi
}
doctor() {  # doctor NAME SED_EXPRESSION: a copy of the RTOS run with target.txt edited
  mkdir -p "$work/$1"
  sed "$2" "$run/target.txt" >"$work/$1/target.txt"
  cmp -s "$run/target.txt" "$work/$1/target.txt" && { echo "rtos_checker_self_test: '$2' changed nothing" >&2; exit 1; }
  return 0
}
# The untouched inputs pass (otherwise the rejections prove nothing).
"$scripts/check_rtos_run.sh" "$run" $shift_bits $bound "$map" >/dev/null
"$scripts/check_same_history.sh" "$run/target.txt" "$bare/target.txt" >/dev/null
python3 "$scripts/rtos_image_facts.py" isr-calls "$rtos_image" systick_handler >/dev/null

doctor torn 's/^target: torn_sets=0$/target: torn_sets=1/'
expect_rejected torn_set "$scripts/check_rtos_run.sh" "$work/torn" $shift_bits $bound "$map"
doctor overflow 's/^target: telemetry_overflows=0$/target: telemetry_overflows=3/'
expect_rejected ring_overflow "$scripts/check_rtos_run.sh" "$work/overflow" $shift_bits $bound "$map"
doctor lost 's/^target: telemetry_records=\([0-9]*\)$/target: telemetry_records=1\1/'
expect_rejected telemetry_record_count "$scripts/check_rtos_run.sh" "$work/lost" $shift_bits $bound "$map"
doctor jitter 's/^target: tick_latency_max_counts=.*/target: tick_latency_max_counts=3/'
expect_rejected jitter_over_bound "$scripts/check_rtos_run.sh" "$work/jitter" $shift_bits $bound "$map"
doctor oversized 's/^target: master_oversized_sent=\([0-9]*\)$/target: master_oversized_sent=1\1/'
expect_rejected oversized_not_refused "$scripts/check_rtos_run.sh" "$work/oversized" $shift_bits $bound "$map"
doctor unexpected 's/^target: master_unexpected_responses=0$/target: master_unexpected_responses=1/'
expect_rejected unexpected_response "$scripts/check_rtos_run.sh" "$work/unexpected" $shift_bits $bound "$map"
doctor stack 's/^target: task telemetry stack_used_bytes=[0-9]*/target: task telemetry stack_used_bytes=2000/'
expect_rejected task_stack_over_budget "$scripts/check_rtos_run.sh" "$work/stack" $shift_bits $bound "$map"
doctor overrun 's/^target: watchdog_overruns=0$/target: watchdog_overruns=1/'
expect_rejected watchdog_overrun "$scripts/check_rtos_run.sh" "$work/overrun" $shift_bits $bound "$map"
expect_rejected no_stress_activations "$scripts/check_rtos_run.sh" "$run" $shift_bits $bound "$map" stress
doctor checksum 's/^history checksum: \(.*\)$/history checksum: 0\1/'
expect_rejected other_history "$scripts/check_same_history.sh" "$work/checksum/target.txt" "$bare/target.txt"
# The call walk must name a kernel function when one is reachable (the kernel's own tick
# handler reaches xTaskIncrementTick), and refuse a handler that does not do the tick's work.
expect_rejected kernel_reachable python3 "$scripts/rtos_image_facts.py" isr-calls "$rtos_image" kernel_timer_handler xPortSysTickHandler
expect_rejected not_the_tick python3 "$scripts/rtos_image_facts.py" isr-calls "$bare_image" reset_handler
exit $failed
