#!/bin/bash
# The CAN scenarios, run inside the UML guest (guest_init.sh) with vcan0 and vcan1 up. Each
# scenario writes $RTHS_SESSION_DIR/<name>.result: PASS, or FAIL: and every check that failed.
# Logs of every program stay in the session directory.
S=$RTHS_SESSION_DIR R=$RTHS_BIN T=$RTHS_TOOLS SRC=$RTHS_SOURCE
cd "$S" || exit 1

# ---- helpers ----------------------------------------------------------------------------
fail=""
check() {  # check DESCRIPTION COMMAND...: records DESCRIPTION as failed unless COMMAND succeeds
  local what=$1; shift
  if ! "$@" >> "$S/$scenario.log" 2>&1; then fail="${fail:+$fail; }$what"; echo "check failed: $what" >> "$S/$scenario.log"; fi
}
begin() { scenario=$1; fail=""; : > "$S/$scenario.log"; echo "$(date +%T) == $scenario"; }
finish() {
  if [ -z "$fail" ]; then echo PASS > "$S/$scenario.result"; else echo "FAIL: $fail" > "$S/$scenario.result"; fi
  echo "$(date +%T) == $scenario: $(cat "$S/$scenario.result")"
}
image_crc() { printf "0x%08X" "0x$(od -An -tx4 -j2656 -N4 "$1" | tr -d ' ')"; }
wait_for() {  # wait_for FILE PATTERN [TENTHS]: until FILE contains PATTERN
  local tries=${3:-100}
  while [ $tries -gt 0 ]; do grep -q -- "$2" "$1" 2>/dev/null && return 0; sleep 0.1; tries=$((tries - 1)); done
  echo "timed out waiting for '$2' in $1"; return 1
}
start_node() {  # start_node NAME IFACE STORE [OPTIONS...]: sets node_pid
  local name=$1 iface=$2 store=$3; shift 3
  "$R" node --iface "$iface" --store "$store" "$@" > "$S/$name.node.log" 2>&1 &
  node_pid=$!
  wait_for "$S/$name.node.log" "serving XCP" || cat "$S/$name.node.log"
}
stop_pid() {  # TERM, then KILL if it has not gone within 3 s
  kill -TERM "$1" 2>/dev/null
  local tries=30
  while kill -0 "$1" 2>/dev/null && [ $tries -gt 0 ]; do sleep 0.1; tries=$((tries - 1)); done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}
start_relay() {  # start_relay NAME OPTIONS...: sets relay_pid
  local name=$1; shift
  "$T/can_fault_relay" --master vcan0 --node vcan1 "$@" > "$S/$name.relay.log" 2>&1 &
  relay_pid=$!
  wait_for "$S/$name.relay.log" "relay:"
}
upload() {  # upload NAME ARGS...: runs rths upload, sets rc; stdout/stderr in NAME.out/.err
  local name=$1; shift
  timeout 60 "$R" upload "$@" > "$S/$name.out" 2> "$S/$name.err"
  rc=$?
  echo "rths upload $* -> exit $rc" >> "$S/$scenario.log"
  cat "$S/$name.err" >> "$S/$scenario.log"
}

echo "$(date +%T) session start"
# ---- images -------------------------------------------------------------------------------
if "$R" design "$SRC/examples/designs/thesis-hinf.json" --image "$S/designed.img" > "$S/design.log" 2>&1; then
  echo "image: designed with rths design (examples/designs/thesis-hinf.json)"
else
  echo "image: rths design failed (see design.log); using a linear inverse image instead"
  "$T/can_make_image" "$S/designed.img" --alpha 15 --design-id 0x15
fi
"$T/can_make_image" "$S/alpha12.img" --alpha 12 --design-id 0x12
"$T/can_make_image" "$S/bumpless.img" --alpha 13 --design-id 0x13 --bumpless
"$T/can_make_image" "$S/badcrc.img" --alpha 14 --design-id 0xBAD --break-crc
"$T/can_make_image" "$S/badlayout.img" --alpha 14 --design-id 0xBAD2 --layout 7
designed_crc=$(image_crc "$S/designed.img")
alpha12_crc=$(image_crc "$S/alpha12.img")

# ---- 1. upload, verify, activate; the store holds it; restart; the next run uses it -------
begin upload_activate
store="$S/store-main"
start_node main vcan0 "$store"
candump -L -r 4194304 vcan0 > "$S/upload.candump" &
candump_pid=$!
sleep 0.3
upload upload_activate --iface vcan0 "$S/designed.img"
sleep 0.2
stop_pid $candump_pid
check "upload exits 0" test "$rc" = 0
check "upload reports the activated set" grep -q "^activated: crc $designed_crc" "$S/upload_activate.out"
check "upload shows progress" grep -q "^download: 2664/2664 bytes" "$S/upload_activate.err"
check "upload verified the checksum" grep -q "^checksum: ok" "$S/upload_activate.err"
check "upload read the active page back" grep -q "^read back: ok (2664 bytes match)" "$S/upload_activate.err"
check "the store holds the image" cmp "$store/active.img" "$S/designed.img"
check "the node took the set" grep -q "activated: crc $designed_crc" "$S/main.node.log"
check "candump: CONNECT" grep -q " 7F0#FF00$" "$S/upload.candump"
check "candump: CONNECT response" grep -q " 7F1#FF01C0080800" "$S/upload.candump"
check "candump: GET_SEED / UNLOCK" grep -q " 7F0#F70" "$S/upload.candump"
check "candump: DOWNLOAD" grep -q " 7F0#F0FC" "$S/upload.candump"
check "candump: DOWNLOAD_NEXT" grep -q " 7F0#EFF6" "$S/upload.candump"
check "candump: BUILD_CHECKSUM over the CRC-covered bytes (2656)" grep -q " 7F0#F3000000600A0000$" "$S/upload.candump"
check "candump: BUILD_CHECKSUM over the CRC field and tail (8)" grep -q " 7F0#F300000008000000$" "$S/upload.candump"
check "candump: activation (SET_CAL_PAGE ECU page 1)" grep -q " 7F0#EB010001$" "$S/upload.candump"
# 2664 bytes at 6 a frame need at least 444 DOWNLOAD/DOWNLOAD_NEXT frames: fewer means the
# log lost frames, and the bus-time numbers from it would be wrong.
check "candump: the log is complete (>= 444 data frames)" test "$(grep -cE ' 7F0#(F0|EF)' "$S/upload.candump")" -ge 444
"$R" bus-time "$S/upload.candump" --payload 2664 > "$S/bus-time.txt" 2>&1
check "bus-time report" grep -q "^efficiency:" "$S/bus-time.txt"
"$R" status --iface vcan0 > "$S/status-1.out" 2>&1
check "status shows the active set" grep -q "^active set: crc $designed_crc" "$S/status-1.out"
# Restart: the node boots with the persisted set.
stop_pid $node_pid
start_node main-restart vcan0 "$store"
check "after restart the node boots from the store" grep -q "boot: active set from $store/active.img: crc $designed_crc" "$S/main-restart.node.log"
"$R" status --iface vcan0 > "$S/status-2.out" 2>&1
check "after restart status shows the set" grep -q "^active set: crc $designed_crc" "$S/status-2.out"
check "after restart status says persisted" grep -q "^boot source: persisted set" "$S/status-2.out"
# The board's next run takes the active set from the store.
/usr/bin/python3 - "$SRC/examples/tests/thesis-worst-case-5hz.json" "$S" "$store" << 'PY'
import json, os, sys
source, session, store = sys.argv[1:4]
base = os.path.dirname(source)
test = json.load(open(source))
test["ground_motion"]["file"] = os.path.normpath(os.path.join(base, test["ground_motion"]["file"]))
if isinstance(test["rig"], str):
    test["rig"] = os.path.normpath(os.path.join(base, test["rig"]))
test["duration_s"] = 0.25
for name, controller in (("run-from-store", {"store": store}), ("run-from-image", {"image": session + "/designed.img"})):
    test["controller"] = controller
    json.dump(test, open(os.path.join(session, name + ".json"), "w"), indent=1)
PY
"$R" run "$S/run-from-store.json" --out "$S/run-from-store" --force > "$S/run-from-store.out" 2>&1
check "rths run with the store exits 0" test $? = 0
check "rths run uses the stored set" grep -q "^controller: .* from the store $store/active.img" "$S/run-from-store.out"
"$R" run "$S/run-from-image.json" --out "$S/run-from-image" --force > "$S/run-from-image.out" 2>&1
check "the run from the store equals the run from the image file" \
  test "$(grep '^history checksum' "$S/run-from-store.out")" = "$(grep '^history checksum' "$S/run-from-image.out")"
finish

# ---- 2. wrong CRC: refused by the tool, and (sent anyway) by the node ----------------------
begin wrong_crc
upload wrong_crc_local --iface vcan0 "$S/badcrc.img"
check "the tool refuses it locally (exit 1)" test "$rc" = 1
check "the tool says CRC mismatch" grep -q "invalid coefficient image: CRC mismatch" "$S/wrong_crc_local.err"
upload wrong_crc --iface vcan0 --no-local-check "$S/badcrc.img"
check "the node refuses it (exit 3)" test "$rc" = 3
check "the tool reports the node's reason" grep -q "activate: the node refused the coefficient set: CRC mismatch" "$S/wrong_crc.err"
check "the store is unchanged" cmp "$store/active.img" "$S/designed.img"
"$R" status --iface vcan0 > "$S/status-3.out" 2>&1
check "the active set is unchanged" grep -q "^active set: crc $designed_crc" "$S/status-3.out"
check "status shows the last refusal" grep -q "^last activation: CRC mismatch" "$S/status-3.out"
finish

# ---- 3. wrong layout version ----------------------------------------------------------------
begin wrong_layout
upload wrong_layout --iface vcan0 --no-local-check "$S/badlayout.img"
check "the node refuses it (exit 3)" test "$rc" = 3
check "the tool reports the layout" grep -q "refused the coefficient set: unsupported layout version" "$S/wrong_layout.err"
check "the store is unchanged" cmp "$store/active.img" "$S/designed.img"
finish

# ---- 4. wrong seed & key secret -------------------------------------------------------------
begin wrong_key
upload wrong_key --iface vcan0 --secret "not-the-lab-key!" "$S/alpha12.img"
check "refused (exit 3)" test "$rc" = 3
check "the tool says the key was refused" grep -q "unlock: .*ERR_ACCESS_LOCKED.*the key was refused" "$S/wrong_key.err"
check "the store is unchanged" cmp "$store/active.img" "$S/designed.img"
stop_pid $node_pid
finish

# ---- 5. upload while a test runs -----------------------------------------------------------
begin upload_while_running
store="$S/store-running"
start_node running vcan0 "$store" --test-running
upload running_plain --iface vcan0 "$S/alpha12.img"
check "a plain set is refused (exit 3)" test "$rc" = 3
check "the tool says why" grep -q "refused the coefficient set: refused while a test is running" "$S/running_plain.err"
check "nothing was stored" test ! -e "$store/active.img"
upload running_bumpless --iface vcan0 "$S/bumpless.img"
check "a bumpless set is taken (exit 0)" test "$rc" = 0
check "the store holds the bumpless set" cmp "$store/active.img" "$S/bumpless.img"
stop_pid $node_pid
finish

# ---- 6. faults between the two ends: uploads still complete, or change nothing -------------
begin relay_faults
store="$S/store-relay"
start_node relay vcan1 "$store"
for seed in 1 2; do
  image="$S/alpha12.img"; [ $((seed % 2)) = 0 ] && image="$S/designed.img"
  start_relay faults-$seed --drop 0.02 --duplicate 0.02 --reorder 0.02 --corrupt 0.01 --seed $seed
  upload relay_faults_$seed --iface vcan0 --retries 10 --total-timeout-s 40 "$image"
  stop_pid $relay_pid
  cat "$S/faults-$seed.relay.log" >> "$S/relay_faults.log"
  check "seed $seed: the upload completes despite the faults (exit 0)" test "$rc" = 0
  check "seed $seed: the store holds exactly the image" cmp "$store/active.img" "$image"
  check "seed $seed: the relay did inject faults" grep -Eq "dropped [1-9]|corrupted [1-9]" "$S/faults-$seed.relay.log"
done
finish

begin relay_blackout
cp "$store/active.img" "$S/before-blackout.img"
start_relay blackout --drop 0.8 --seed 9
upload relay_blackout --iface vcan0 --retries 2 --timeout-ms 50 --total-timeout-s 20 "$S/bumpless.img"
stop_pid $relay_pid
check "the tool gives up (exit 4)" test "$rc" = 4
check "the tool says there was no response" grep -q "no response to" "$S/relay_blackout.err"
check "the store is unchanged" cmp "$store/active.img" "$S/before-blackout.img"
stop_pid $node_pid
finish

# ---- 7. the node killed mid-upload ----------------------------------------------------------
begin node_killed
store="$S/store-killed"
start_node killed vcan1 "$store"
start_relay slow --delay-ms 2 --seed 1
# Each frame waits 2 ms in the relay, so a block's answer comes ~90 ms after its last frame.
upload killed_first --iface vcan0 --timeout-ms 400 "$S/alpha12.img"
check "the first upload completes" test "$rc" = 0
"$R" upload --iface vcan0 --timeout-ms 400 "$S/designed.img" > "$S/killed_second.out" 2> "$S/killed_second.err" &
tool_pid=$!
wait_for "$S/killed_second.err" "^download: 1[0-9][0-9][0-9]/2664" 300
kill -KILL $node_pid
wait $node_pid 2>/dev/null
wait $tool_pid
rc=$?
cat "$S/killed_second.err" >> "$S/node_killed.log"
stop_pid $relay_pid
check "the tool fails (exit 4)" test "$rc" = 4
check "the tool says where: download, no response" grep -q "^rths upload: download: .*no response to" "$S/killed_second.err"
check "the store still holds the first set" cmp "$store/active.img" "$S/alpha12.img"
start_node killed-restart vcan0 "$store"
check "after restart the node runs the first set" grep -q "boot: active set from $store/active.img: crc $alpha12_crc" "$S/killed-restart.node.log"
stop_pid $node_pid
finish
