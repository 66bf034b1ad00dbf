#!/bin/sh
# A FreeRTOS image's run (bsp/mps2-an386/rtos/rtos_main.cpp), from its console:
#   check_rtos_run.sh RUN_DIR ICOUNT_SHIFT JITTER_BOUND_COUNTS IMAGE.map [stress]
#  - every tick ran in the interrupt and reached telemetry through the ring: ISR entries =
#    ticks = records the telemetry task drained, no ring overflow;
#  - no torn set: every set the tick took passed its CRC in the tick (0 failed);
#  - the transport: no unexpected response, every oversized frame refused by the transport;
#  - the tick's start jitter (its latency after the end of its timer period, max - min over the
#    run, run_report.hpp) stayed within JITTER_BOUND_COUNTS 25 MHz counts with every task busy
#    (the idle task's share is printed), and the watchdog saw no overrun or missed tick;
#  - nothing tripped (stress: no watchdog cause tripped; a control cause may, see below);
#  - stacks: each task used at most 3/4 of its stack, the interrupts at most 1/8 of the main
#    stack (painted);
#  - stress: at least 20 sets published over the transport and each one taken (and checked) by
#    the tick, corrupted sets refused, malformed frames answered with their errors.
# Prints the numbers docs/target.md quotes: jitter (counts, instructions at the run's -icount
# shift, microseconds at the board's 25 MHz), CPU load and stack per task, kernel flash/RAM.
set -eu
run=$1
shift_bits=$2
bound=$3
map=$4
mode=${5:-plain}
file="$run/target.txt"
value() {
  v=$(sed -n "s/^target: $1=//p" "$file")
  if [ -z "$v" ]; then echo "check_rtos_run: no '$1' in $file" >&2; exit 1; fi
  echo "$v"
}
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }
[ "$(value rtos)" = 1 ] || fail "not a FreeRTOS image's report"
ticks=$(sed -n 's/^ticks: \([0-9]*\) .*/\1/p' "$file")
isr=$(value isr_entries)
[ -n "$ticks" ] && [ "$ticks" -gt 0 ] || fail "no ticks"
[ "$isr" = "$ticks" ] || fail "ISR entries $isr != ticks $ticks"
[ "$(value telemetry_records)" = "$ticks" ] || fail "telemetry drained $(value telemetry_records) records of $ticks"
[ "$(value telemetry_overflows)" = 0 ] || fail "the telemetry ring overflowed $(value telemetry_overflows) times"
[ "$(value torn_sets)" = 0 ] || fail "$(value torn_sets) sets failed their CRC in the tick"
[ "$(value master_unexpected_responses)" = 0 ] || fail "$(value master_unexpected_responses) unexpected responses on the transport"
[ "$(value transport_refused_oversized)" = "$(value master_oversized_sent)" ] ||
  fail "the transport refused $(value transport_refused_oversized) of $(value master_oversized_sent) oversized frames"
[ "$(value watchdog_overruns)" = 0 ] || fail "the watchdog saw $(value watchdog_overruns) overruns"
[ "$(value watchdog_missed_ticks)" = 0 ] || fail "the watchdog saw $(value watchdog_missed_ticks) missed ticks"
cause=$(value trip_cause)
# Under stress every activation re-initialises the controller's state from the last command
# (bumpless transfer); the supervisor may then trip on tracking error, which is its job. A
# watchdog cause would mean the tick did not keep its period: never allowed.
if [ "$mode" = stress ]; then
  case $cause in tick_overrun|missed_ticks) fail "the watchdog tripped under stress: $cause" ;; esac
else
  [ "$cause" = none ] || fail "the supervisor tripped: $cause"
fi
latency_min=$(value tick_latency_min_counts)
latency_max=$(value tick_latency_max_counts)
latency_mean=$(value tick_latency_mean_counts)
[ $((latency_max - latency_min)) -le "$bound" ] || fail "tick start jitter $((latency_max - latency_min)) counts (latency $latency_min .. $latency_max): over $bound counts"
stack_size=$(value stack_size_bytes)
isr_stack=$(value isr_stack_used_bytes)
[ $((isr_stack * 8)) -le "$stack_size" ] || fail "the interrupts used $isr_stack of $stack_size main-stack bytes (budget 1/8)"
[ "$isr_stack" -gt 0 ] || fail "no interrupt stack use measured"
grep '^target: task ' "$file" | while read -r _ _ name used size _ _; do
  used=${used#stack_used_bytes=}; size=${size#stack_bytes=}
  [ $((used * 4)) -le $((size * 3)) ] || { echo "FAIL: task $name used $used of $size stack bytes (budget 3/4)" >&2; exit 1; }
done || failed=1
if [ "$mode" = stress ]; then
  published=$(value activations_published)
  [ "$published" -ge 20 ] || fail "only $published sets published over the transport"
  [ "$(value sets_checked_by_tick)" = "$published" ] || fail "the tick took $(value sets_checked_by_tick) of $published published sets"
  [ "$(value master_activations_accepted)" = "$published" ] || fail "the master saw $(value master_activations_accepted) accepted, the node published $published"
  [ "$(value master_corrupted_sets_refused)" -ge 1 ] || fail "no corrupted set was refused"
  malformed=$(value master_malformed_refused)
  [ "$malformed" -ge 8 ] && [ $((malformed % 8)) = 0 ] || fail "malformed frames refused: $malformed (8 per batch expected)"
  case $(value active_design_id) in 2783379466|2783379467) ;; *) fail "the active set is neither A nor B: $(value active_design_id)" ;; esac
else
  [ "$(value activations_published)" = 0 ] || fail "sets were published in a run without stress"
fi
instructions_per_count=$(awk -v s="$shift_bits" 'BEGIN { printf "%.4g", 40 / 2 ^ s }')
echo "ticks $ticks = ISR entries = telemetry records; ring overflows 0; torn sets 0"
awk -v lo="$latency_min" -v hi="$latency_max" -v m="$latency_mean" -v ipc="$instructions_per_count" -v s="$shift_bits" 'BEGIN {
  printf "tick start latency after its period (all tasks busy, -icount shift=%d: %s instructions per 25 MHz count, resolution 1 count), relative to tick 0: min %d, max %d, mean %.3f counts; jitter (max - min) %d counts = %.1f instructions = %.2f us at 25 MHz (one instruction a cycle); mean %.1f instructions = %.3f us\n", s, ipc, lo, hi, m, hi - lo, (hi - lo) * ipc, (hi - lo) * ipc / 25, m * ipc, m * ipc / 25 }'
echo "CPU (each task without the tick interrupt's time; the interrupt: $(value isr_load_percent) %):"
echo "stack: interrupts $isr_stack of $stack_size bytes (main stack, painted)"
grep '^target: task ' "$file" | sed 's/^target: /  /'
python3 "$(dirname "$0")/rtos_image_facts.py" kernel-footprint "$map"
if [ "$mode" = stress ]; then
  echo "stress: supervisor: $cause$( [ "$cause" = none ] || echo " at tick $(value trip_tick)")"
  echo "stress: $(value activations_published) sets published and taken (CRC checked in the tick), $(value master_activations_busy) busy answers, $(value master_corrupted_sets_refused) corrupted sets refused, $(value master_malformed_refused) malformed frames refused with their errors, $(value transport_refused_oversized) oversized frames refused by the transport"
fi
exit $failed
