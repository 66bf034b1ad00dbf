#!/bin/sh
# The single-step profile of one tick (bsp/mps2-an386/profile_tick.sh) against the timer: the
# profiled tick's instruction count must lie within the run's measured per-tick range
# (tick_counts_min .. tick_counts_max, 40 instructions a count, +-40), and every instruction
# must belong to a known function.
#   check_tick_profile.sh PROFILE_SCRIPT IMAGE.elf RUN_DIR OUT_DIR
set -eu
profile=$1
image=$2
run=$3
out=$4
sh "$profile" "$image" 3000 "$out" >"$out.txt"
cat "$out.txt"
value() { sed -n "s/^target: $1=//p" "$run/target.txt"; }
total=$(sed -n 's/^tick 3000: \([0-9]*\) instructions$/\1/p' "$out.txt")
low=$(( $(value tick_counts_min) * 40 - 40 ))
high=$(( $(value tick_counts_max) * 40 + 40 ))
failed=0
[ -n "$total" ] || { echo "FAIL: no total in the profile" >&2; exit 1; }
if [ "$total" -lt "$low" ] || [ "$total" -gt "$high" ]; then
  echo "FAIL: the profiled tick has $total instructions, the timer measured $low..$high" >&2
  failed=1
fi
if grep -q '  ?$' "$out.txt"; then echo "FAIL: instructions outside every known function" >&2; failed=1; fi
[ $failed -eq 0 ] && echo "profiled tick: $total instructions, inside the timer's $low..$high"
exit $failed
