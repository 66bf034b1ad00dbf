#!/bin/sh
# Host side of the A53 CAN scenarios: boots User-Mode Linux once with guest_init.sh, which runs
# scenarios.sh inside (QEMU with the A53 image runs inside the guest, on the guest's vcan0);
# each scenario writes SESSION_DIR/<name>.result (PASS or FAIL: why).
#   run_session.sh SESSION_DIR RTHS_BIN TOOLS_DIR SOURCE_DIR A53_IMAGE
set -u
session=$1 rths=$2 tools=$3 source=$4 image=$5
rm -rf "$session" && mkdir -p "$session"
if ! command -v linux.uml > /dev/null; then
  echo "linux.uml not found: install user-mode-linux (host-tools/setup-debian.sh)" | tee "$session/session.log"
  exit 1
fi
if [ ! -f "$image" ]; then
  echo "the A53 image $image is missing (target_a53_image_build builds it)" | tee "$session/session.log"
  exit 1
fi
timeout 560 linux.uml mem=768M root=/dev/root rootfstype=hostfs rootflags=/ rw \
  init="$source/tests/can-a53/guest_init.sh" con=null con0=fd:0,fd:1 \
  RTHS_SESSION_DIR="$session" RTHS_BIN="$rths" RTHS_TOOLS="$tools" RTHS_SOURCE="$source" RTHS_A53_IMAGE="$image" \
  < /dev/null > "$session/uml-console.log" 2>&1
status=$?
if ! grep -q "SESSION DONE" "$session/session.log" 2>/dev/null; then
  echo "the UML session did not finish (linux.uml exit $status); console:"
  tail -20 "$session/uml-console.log"
  tail -40 "$session/session.log" 2>/dev/null
  exit 1
fi
cat "$session/session.log"
grep -H . "$session"/*.result
exit 0
