#!/bin/sh
# The run is driven by the tick timer, not a busy loop, at exactly the rig's tick rate R (from
# the summary's "ticks: N (T s at R Hz)"; 1024 Hz for the thesis) of virtual time:
#  - every tick ran in an interrupt (ISR entries = ticks), and before each one the main loop
#    had been asleep in WFI (wake-ups = ticks);
#  - each tick started within one 25 MHz count (40 ns) of its ideal instant k / R s on a
#    second, independent timer (CMSDK timer 1), so the fractional reload holds the rate exact;
#  - the first-to-last span agrees with (ticks - 1) / R s within one count, and with
#    QEMU's own virtual clock (the FPGA's 100 Hz counter) within 1 centisecond.
# It also prints the instructions per tick measured on the virtual clock, and holds the worst
# tick to BUDGET_PERCENT of the period at the AN386's 25 MHz (default 100: it must fit; "none":
# not held, for a rate the image is not meant to sustain at 25 MHz).
#   check_timer_driven.sh RUN_DIR [BUDGET_PERCENT]
set -eu
run=$1
budget_percent=${2:-100}
file="$run/target.txt"
value() {
  v=$(sed -n "s/^target: $1=//p" "$file")
  if [ -z "$v" ]; then echo "check_timer_driven: no '$1' in $file" >&2; exit 1; fi
  echo "$v"
}
ticks=$(sed -n 's/^ticks: \([0-9]*\) .*/\1/p' "$file")
rate=$(sed -n 's/^ticks: [0-9]* (.* s at \([0-9]*\) Hz)$/\1/p' "$file")
[ -n "$rate" ] || { echo "check_timer_driven: no tick rate in the summary's ticks line ($file)" >&2; exit 1; }
period_counts=$((25000000 / rate))
host_ticks=$(sed -n 's/^ticks: \([0-9]*\) .*/\1/p' "$run/host.txt")
isr=$(value isr_entries)
wakeups=$(value wfi_wakeups)
clock_hz=$(value clock_hz)
span=$(value first_to_last_tick_counts)
earliest=$(value tick_start_error_min_counts_x1024)
latest=$(value tick_start_error_max_counts_x1024)
centiseconds=$(value fpgaio_centiseconds)
tick_mean=$(value tick_counts_mean)
tick_max=$(value tick_counts_max)
rig_mean=$(value rig_counts_mean)
calibration_instructions=$(value calibration_instructions)
calibration_counts=$(value calibration_counts)
stack_size=$(value stack_size_bytes)
stack_configuration=$(value stack_used_configuration_bytes)
stack_run=$(value stack_used_run_bytes)
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }

[ -n "$ticks" ] && [ "$ticks" -gt 0 ] || fail "no ticks in the target summary"
[ "$ticks" = "$host_ticks" ] || fail "target ran $ticks ticks, the host $host_ticks"
[ "$isr" = "$ticks" ] || fail "ISR entries $isr != ticks $ticks"
[ "$wakeups" = "$ticks" ] || fail "WFI wake-ups $wakeups != ticks $ticks"
[ "$clock_hz" = 25000000 ] || fail "board clock $clock_hz Hz, expected 25 MHz"
# errors in 1/1024 of a count: one count is 1024
[ "$earliest" -gt -1024 ] || fail "a tick started $earliest/1024 counts before its ideal instant (bound: 1 count)"
[ "$latest" -lt 1024 ] || fail "a tick started $latest/1024 counts after its ideal instant (bound: 1 count)"
span_error=$(awk -v s="$span" -v n="$ticks" -v r="$rate" 'BEGIN { printf "%.0f", s * r - (n - 1) * 25000000 }')
[ "$span_error" -gt "-$rate" ] && [ "$span_error" -lt "$rate" ] || fail "first-to-last span $span counts is $span_error/$rate counts off (ticks - 1) * 25e6 / $rate"
expected_cs=$(awk -v n="$ticks" -v r="$rate" 'BEGIN { printf "%.0f", n * 100 / r }')
cs_error=$((centiseconds - expected_cs))
[ "$cs_error" -ge -1 ] && [ "$cs_error" -le 1 ] || fail "QEMU virtual clock: $centiseconds cs, expected $expected_cs cs for $ticks ticks"

# The instruction numbers assume 40 instructions per count: a loop of known length must show it
# (within two counts: the clock reads around the loop and the quantisation).
calibration_error=$((calibration_counts * 40 - calibration_instructions))
[ "$calibration_error" -ge -80 ] && [ "$calibration_error" -le 80 ] || fail "a $calibration_instructions-instruction loop took $calibration_counts counts: not 40 instructions per count"

# Budgets. Stack: the painted depth must leave a quarter of the stack unused (and the run,
# which the tick's interrupt adds to, must be a small part). Time: the worst tick must fit
# BUDGET_PERCENT of one period at the AN386's 25 MHz even at one instruction per cycle (a
# necessary condition: 24 414 instructions are one period).
[ $((stack_configuration * 4)) -le $((stack_size * 3)) ] || fail "configuration used $stack_configuration of $stack_size stack bytes (budget 75%)"
[ $((stack_run * 8)) -le "$stack_size" ] || fail "the run used $stack_run of $stack_size stack bytes (budget 12.5%)"
if [ "$budget_percent" != none ]; then
  [ $((tick_max * 40 * 100)) -le $((period_counts * budget_percent)) ] ||
    fail "worst tick $((tick_max * 40)) instructions: more than $budget_percent% of the period at 25 MHz ($((period_counts * budget_percent / 100)))"
fi

echo "ticks $ticks, ISR entries $isr, WFI wake-ups $wakeups"
echo "tick start vs ideal grid: $earliest .. $latest (1/1024 counts of 25 MHz; bound +-1024 = 40 ns)"
echo "first-to-last tick: $span counts = (ticks-1)*25e6/$rate $( [ "$span_error" -ge 0 ] && echo +)$span_error/$rate counts; FPGA virtual clock $centiseconds cs"
echo "calibration: $calibration_instructions instructions = $calibration_counts counts (40 per count expected)"
echo "stack: configuration $stack_configuration, run $stack_run of $stack_size bytes (painted)"
awk -v t="$tick_mean" -v m="$tick_max" -v r="$rig_mean" -v hz="$rate" 'BEGIN {
  period_us = 1e6 / hz
  printf "instructions per control tick (icount shift=0: 40 per 25 MHz count, +-40): mean %.0f, max %.0f; per replay-rig step: mean %.0f\n", t * 40, m * 40, r * 40
  # A Cortex-M4 retires at most one instruction per cycle: the worst tick needs at least this.
  printf "worst tick >= %.0f us at the MPS2 FPGA clock of 25 MHz (%.0f%% of the %.1f us period at %d Hz), >= %.0f us at 168 MHz (%.1f%%), >= %.1f us at 216 MHz (%.1f%%)\n", m * 40 / 25, m * 40 / 25 / period_us * 100, period_us, hz, m * 40 / 168, m * 40 / 168 / period_us * 100, m * 40 / 216, m * 40 / 216 / period_us * 100 }'
exit $failed
