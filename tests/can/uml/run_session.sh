#!/bin/sh
# Host side of the CAN scenarios: boots User-Mode Linux once with guest_init.sh, which runs
# scenarios.sh inside; each scenario writes SESSION_DIR/<name>.result (PASS or FAIL: why).
#   run_session.sh SESSION_DIR RTHS_BIN TOOLS_DIR SOURCE_DIR
set -u
session=$1 rths=$2 tools=$3 source=$4
rm -rf "$session" && mkdir -p "$session"
if ! command -v linux.uml > /dev/null; then
  echo "linux.uml not found: install user-mode-linux (host-tools/setup-debian.sh)" | tee "$session/session.log"
  exit 1
fi
# The UML kernel passes unknown name=value parameters to init as its environment.
timeout 580 linux.uml mem=512M root=/dev/root rootfstype=hostfs rootflags=/ rw \
  init="$source/tests/can/uml/guest_init.sh" con=null con0=fd:0,fd:1 \
  RTHS_SESSION_DIR="$session" RTHS_BIN="$rths" RTHS_TOOLS="$tools" RTHS_SOURCE="$source" \
  < /dev/null > "$session/uml-console.log" 2>&1
status=$?
if ! grep -q "SESSION DONE" "$session/session.log" 2>/dev/null; then
  echo "the UML session did not finish (linux.uml exit $status); console:"
  tail -20 "$session/uml-console.log"
  cat "$session/session.log" 2>/dev/null | tail -40
  exit 1
fi
grep -H . "$session"/*.result
exit 0
