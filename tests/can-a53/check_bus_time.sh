#!/bin/sh
# Upload time and bus efficiency into the A53 image, classic CAN and CAN FD with BRS, from the
# candump logs the UML session kept (SESSION_DIR/classic.candump, brs.candump), on the host:
#   check_bus_time.sh SESSION_DIR RTHS
# Bus time is computed from the frames themselves (rths bus-time: every frame's bits with its
# stuff bits, at 1 Mbit/s nominal, 2 Mbit/s data phase with BRS); the wall time is the candump
# time stamps inside UML, first command to last answer (the emulated node's and the guest's
# speed, not the bus's). Checked: both logs complete (the download's frame count at least what
# 2704 bytes need: 451 classic at 6 a frame, 44 FD at 62), and the efficiency reported; the
# numbers are written to SESSION_DIR/bus-time.txt (a Show: no bound on time is asserted).
set -eu
session=$1 rths=$2
out="$session/bus-time.txt"
: > "$out"
failed=0
for log in classic brs; do
  file="$session/$log.candump"
  [ -s "$file" ] || { echo "FAIL: no candump log $file (did the session run?)" >&2; exit 1; }
  if [ "$log" = classic ]; then
    frames=$(grep -cE ' 7F0#(F0|EF)' "$file" || true); need=451
    "$rths" bus-time "$file" --payload 2704 > "$session/$log-bus-time.txt"
  else
    frames=$(grep -cE ' 7F0##.(F0|EF)' "$file" || true); need=44
    "$rths" bus-time "$file" --payload 2704 --data-bitrate 2000000 > "$session/$log-bus-time.txt"
  fi
  [ "$frames" -ge "$need" ] || { echo "FAIL: $log: $frames download frames in the log, 2704 bytes need $need" >&2; failed=1; }
  grep -q '^efficiency:' "$session/$log-bus-time.txt" || { echo "FAIL: $log: no efficiency in the report" >&2; failed=1; }
  first=$(grep -m1 ' 7F0#' "$file" | sed 's/^(\([0-9.]*\)).*/\1/')
  last=$(grep ' 7F1#' "$file" | tail -1 | sed 's/^(\([0-9.]*\)).*/\1/')
  { echo "== $log"; cat "$session/$log-bus-time.txt"
    echo "upload wall time: $(awk -v a="$first" -v b="$last" 'BEGIN { printf "%.3f", b - a }') s (first command to last answer, candump inside UML)"; } >> "$out"
done
cat "$out"
exit $failed
