#!/bin/sh
# The board's tick watchdog on the QEMU image: a fault injected through the image's semihosting
# command line (bsp/mps2-an386/timing_fault_injection.hpp) must trip the supervisor with its
# own cause at the expected tick, and from that tick on the DAC must hold the code written
# just before it (the "hold" reaction of both watchdog causes); a tick that stays inside its
# period must trip nothing.
#   check_watchdog_trip.sh IMAGE.elf OUT_DIR MACHINE EXPECTED_CAUSE EXPECTED_TRIP_TICK ARGUMENT...
# EXPECTED_CAUSE "none" (and any EXPECTED_TRIP_TICK) for a run that must not trip.
# RTHS_QEMU_ICOUNT_SHIFT (environment, default 0): the -icount shift (run_qemu.sh).
set -eu
image=$1
out=$2
machine=$3
cause=$4
trip_tick=$5
shift 5
"$(dirname "$0")/run_qemu.sh" "$image" "$out" "$machine" "$@"
value() { sed -n "s/^target: $1=//p" "$out/target.txt"; }
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }
got_cause=$(value trip_cause)
[ "$got_cause" = "$cause" ] || fail "trip cause '$got_cause', expected '$cause' (arguments: $*)"
if [ "$cause" = none ]; then
  grep -qx 'safety: running' "$out/target.txt" || fail "the run tripped without a cause"
  [ "$(value watchdog_overruns)" = 0 ] || fail "the watchdog counted overruns: $(value watchdog_overruns)"
  [ "$(value watchdog_missed_ticks)" = 0 ] || fail "the watchdog counted missed ticks: $(value watchdog_missed_ticks)"
else
  grep -qx 'safety: tripped' "$out/target.txt" || fail "the summary does not say tripped"
  [ "$(value trip_tick)" = "$trip_tick" ] || fail "tripped at tick '$(value trip_tick)', expected $trip_tick"
  [ "$(value dac_changes_after_trip)" = 0 ] || fail "the DAC moved $(value dac_changes_after_trip) times after the trip (hold)"
fi
[ "$failed" -eq 0 ] && echo "watchdog: $* -> cause $got_cause$( [ "$cause" = none ] || echo " at tick $(value trip_tick), DAC held at $(value dac_before_trip)")"
exit $failed
