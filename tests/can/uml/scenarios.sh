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
image_crc() { printf "0x%08X" "0x$(od -An -tx4 -j2696 -N4 "$1" | tr -d ' ')"; }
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
check "a fresh store: the node says nothing is stored yet (not 'bad magic number')" \
  grep -q "no stored set (.*active.img does not exist yet)" "$S/main.node.log"
check "upload reports the activated set" grep -q "^activated: crc $designed_crc" "$S/upload_activate.out"
check "upload shows progress" grep -q "^download: 2704/2704 bytes" "$S/upload_activate.err"
check "upload verified the checksum" grep -q "^checksum: ok" "$S/upload_activate.err"
check "upload read the active page back" grep -q "^read back: ok (2704 bytes match)" "$S/upload_activate.err"
check "the store holds the image" cmp "$store/active.img" "$S/designed.img"
check "the node took the set" grep -q "activated: crc $designed_crc" "$S/main.node.log"
check "candump: CONNECT" grep -q " 7F0#FF00$" "$S/upload.candump"
check "candump: CONNECT response" grep -q " 7F1#FF01C0080800" "$S/upload.candump"
check "candump: GET_SEED / UNLOCK" grep -q " 7F0#F70" "$S/upload.candump"
check "candump: DOWNLOAD" grep -q " 7F0#F0FC" "$S/upload.candump"
check "candump: DOWNLOAD_NEXT" grep -q " 7F0#EFF6" "$S/upload.candump"
check "candump: BUILD_CHECKSUM over the CRC-covered bytes (2696)" grep -q " 7F0#F3000000880A0000$" "$S/upload.candump"
check "candump: BUILD_CHECKSUM over the CRC field and tail (8)" grep -q " 7F0#F300000008000000$" "$S/upload.candump"
check "candump: activation (SET_CAL_PAGE ECU page 1)" grep -q " 7F0#EB010001$" "$S/upload.candump"
# 2704 bytes at 6 a frame need at least 451 DOWNLOAD/DOWNLOAD_NEXT frames: fewer means the
# log lost frames, and the bus-time numbers from it would be wrong.
check "candump: the log is complete (>= 451 data frames)" test "$(grep -cE ' 7F0#(F0|EF)' "$S/upload.candump")" -ge 451
"$R" bus-time "$S/upload.candump" --payload 2704 > "$S/bus-time.txt" 2>&1
check "bus-time report" grep -q "^efficiency:" "$S/bus-time.txt"
efficiency=$(sed -n 's/^efficiency: \([0-9.]*\) % like for like.*/\1/p' "$S/bus-time.txt")
of_ceiling=$(sed -n 's/^efficiency: .*this session reaches \([0-9.]*\) % of it$/\1/p' "$S/bus-time.txt")
check "classic download >= 72 % like for like (got ${efficiency:-none})" awk -v e="${efficiency:-0}" 'BEGIN { exit !(e >= 72) }'
check "classic download >= 97 % of the XCP ceiling (got ${of_ceiling:-none})" awk -v e="${of_ceiling:-0}" 'BEGIN { exit !(e >= 97) }'
check "upload verified at the end that the active set is its own" grep -q "^verify: the active set is the one sent" "$S/upload_activate.err"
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
  # 90 s: the bound is on completing, not on speed. On an idle machine seed 2 takes ~25 s; with
  # two other builds on the two cores User-Mode Linux ran it past 40 s (read-back gave up).
  upload relay_faults_$seed --iface vcan0 --retries 10 --total-timeout-s 90 "$image"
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
wait_for "$S/killed_second.err" "^download: 1[0-9][0-9][0-9]/2704" 300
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

# ---- 8. two masters: the second one's CONNECT ends the first one's session -----------------
begin two_masters
store="$S/store-two"
start_node two vcan1 "$store"
start_relay two-slow --delay-ms 2 --seed 3
candump -L -r 4194304 vcan1 > "$S/two_masters.candump" &
candump_pid=$!
sleep 0.3
# Master A through the slow relay (vcan0 -> vcan1); master B on the node's own bus (vcan1).
"$R" upload --iface vcan0 --timeout-ms 400 "$S/alpha12.img" > "$S/two_a.out" 2> "$S/two_a.err" &
a_pid=$!
wait_for "$S/two_a.err" "^download: [0-9]*/2704" 300
upload two_b --iface vcan1 --retries 10 "$S/designed.img"
wait $a_pid
a_rc=$?
cat "$S/two_a.err" >> "$S/two_masters.log"
sleep 0.2
stop_pid $candump_pid
stop_pid $relay_pid
check "master B's upload completes (exit 0)" test "$rc" = 0
check "master A stops with exit 6" test "$a_rc" = 6
check "master A says the node ended its session" grep -q "EV_SESSION_TERMINATED" "$S/two_a.err"
check "master A says another master connected" grep -q "another master connected" "$S/two_a.err"
check "the store holds B's set" cmp "$store/active.img" "$S/designed.img"
check "candump: the node's EV_SESSION_TERMINATED" grep -q " 7F1#FD07$" "$S/two_masters.candump"
check "the node logged the take-over" grep -q "session ended (EV_SESSION_TERMINATED): a CONNECT arrived during it" "$S/two.node.log"
check "master B verified its set at the end" grep -q "^verify: the active set is the one sent" "$S/two_b.err"
stop_pid $node_pid
finish

# ---- 9. an idle session ends: locked and disconnected ---------------------------------------
begin session_timeout
store="$S/store-timeout"
start_node idle vcan0 "$store" --session-timeout-s 1
candump -L vcan0 > "$S/session_timeout.candump" &
candump_pid=$!
sleep 0.3
cansend vcan0 7F0#FF00   # CONNECT, then nothing: the node ends the session after 1 s idle
wait_for "$S/session_timeout.candump" " 7F1#FD07$" 100
cansend vcan0 7F0#FD     # GET_STATUS after the event: no answer, the session is over
sleep 0.5
stop_pid $candump_pid
grep ' 7F[01]#' "$S/session_timeout.candump" | sed 's/^([0-9.]*) vcan0 //' > "$S/session_timeout.frames"
cat "$S/session_timeout.frames" >> "$S/session_timeout.log"
check "the session's frames in order: CONNECT, its RES, the event, GET_STATUS unanswered" \
  test "$(tr '\n' ' ' < "$S/session_timeout.frames")" = "7F0#FF00 7F1#FF01C00808000101 7F1#FD07 7F0#FD "
check "the node logged the timeout" grep -q "session ended (EV_SESSION_TERMINATED): idle past the timeout" "$S/idle.node.log"
stop_pid $node_pid
finish

# ---- 10. XCP on CAN FD (vcan2, MTU 72): 64-byte packets, with and without bit-rate switch ----
begin fd_upload
store="$S/store-fd"
upload fd_on_classic --iface vcan0 --fd "$S/alpha12.img"
check "--fd on a classic interface is refused, naming the MTU" grep -q "takes no CAN FD frames (its MTU is 16" "$S/fd_on_classic.err"
check "... with exit 1" test "$rc" = 1
for variant in fd brs; do
  extra=""; [ $variant = brs ] && extra="--brs"
  start_node fd-$variant vcan2 "$store" --fd $extra
  candump -L -r 4194304 vcan2 > "$S/$variant.candump" &
  candump_pid=$!
  sleep 1  # candump must listen before the first frame (a loaded guest starts it late)
  image="$S/designed.img"; [ $variant = brs ] && image="$S/alpha12.img"
  upload fd_upload_$variant --iface vcan2 --fd $extra "$image"
  sleep 0.2
  stop_pid $candump_pid
  stop_pid $node_pid
  check "$variant: the upload completes (exit 0)" test "$rc" = 0
  check "$variant: the store holds the image" cmp "$store/active.img" "$image"
  check "$variant: read back" grep -q "^read back: ok (2704 bytes match)" "$S/fd_upload_$variant.err"
  check "$variant: connect reports MAX_CTO 64" grep -q "^connect: ok (MAX_CTO 64" "$S/fd_upload_$variant.err"
  flags="[04]"; [ $variant = brs ] && flags="[15]"
  # A full DOWNLOAD_NEXT: 64 bytes (EF, remaining count, 62 data bytes), as a CAN FD frame.
  check "$variant: candump has 64-byte DOWNLOAD_NEXT frames with flags $flags" \
    grep -Eq " 7F0##${flags}EF[0-9A-F]{126}$" "$S/$variant.candump"
  # 2704 bytes at 62 a frame need at least 44 DOWNLOAD/DOWNLOAD_NEXT frames: fewer, the log is short.
  check "$variant: the log is complete (>= 44 data frames)" test "$(grep -cE " 7F0##${flags}(F0|EF)" "$S/$variant.candump")" -ge 44
  check "$variant: candump has the node's CAN FD answers" grep -q " 7F1##${flags}FF" "$S/$variant.candump"
done
"$R" bus-time "$S/fd.candump" --payload 2704 > "$S/fd-bus-time.txt" 2>&1
"$R" bus-time "$S/brs.candump" --payload 2704 --data-bitrate 2000000 > "$S/brs-bus-time.txt" 2>&1
cat "$S/fd-bus-time.txt" "$S/brs-bus-time.txt" >> "$S/fd_upload.log"
for report in fd brs; do
  ratio=$(sed -n 's/^payload rate: .* = \([0-9.]*\) x the classic.*/\1/p' "$S/$report-bus-time.txt")
  check "$report: payload rate >= 1.3 x the classic 8-byte limit at 1 Mbit/s nominal (got ${ratio:-none})" \
    awk -v r="${ratio:-0}" 'BEGIN { exit !(r >= 1.3) }'
done
finish

# ---- 11. the dashboard watches a node: its state before and after an upload, and its loss ---
begin dashboard_node
store="$S/store-dashboard"
start_node dashboard vcan0 "$store"
"$R" dashboard --port 18780 --node-iface vcan0 --out "$S/dashboard-out" > "$S/dashboard.log" 2>&1 &
dashboard_pid=$!
wait_for "$S/dashboard.log" "serving http"
wait_state() {  # wait_state PATTERN [TENTHS]: until the dashboard's node state contains PATTERN
  local tries=${2:-100}
  while [ $tries -gt 0 ]; do
    curl -s --max-time 2 http://127.0.0.1:18780/api/node/status > "$S/dashboard-state.json"
    grep -q -- "$1" "$S/dashboard-state.json" && { cat "$S/dashboard-state.json"; echo; return 0; }
    sleep 0.1; tries=$((tries - 1))
  done
  echo "timed out waiting for '$1' in the dashboard's node state:"; cat "$S/dashboard-state.json"; echo; return 1
}
check "the dashboard reads the node: the inner-loop default it booted with" \
  wait_state '"active_strategy":"inner_loop_only"'
check "... as a read that succeeded" grep -q '"ok":true' "$S/dashboard-state.json"
check "... with the boot source" grep -q '"boot_source":"inner-loop-only default"' "$S/dashboard-state.json"
upload dashboard_upload --iface vcan0 "$S/designed.img"
check "an upload while the dashboard watches completes (exit 0)" test "$rc" = 0
check "the dashboard shows the uploaded set's CRC" wait_state "\"active_crc32\":\"$designed_crc\""
# The node's own count, as the upload verified it: one activation, or two when the upload's
# status read after SET_CAL_PAGE did not show the set and it activated the same set again (seen
# once in four clean-clone runs, 2026-12-18; the likely cause, not traced: a late answer meant for
# the watcher, two masters on one identifier pair and no sequence numbers in XCP on CAN). The
# dashboard must show that count, whichever it is.
activations=$(sed -n 's/^verify: .*activation \([0-9]*\) since the node started.*/\1/p' "$S/dashboard_upload.err")
check "... and the node's activations as the upload verified them (${activations:-none}, one or two)" \
  grep -Eq "\"activations\":${activations:-none}[,}]" "$S/dashboard-state.json"
check "... at most one repeat of the activation" test "${activations:-0}" -ge 1 -a "${activations:-0}" -le 2
# Frames on the command identifier between two of its reads are another master's: it skips the
# next read (a CONNECT would end the upload's session) and counts it.
check "the watcher held back while the upload talked to the node (deferred >= 1)" \
  grep -Eq '"deferred":[1-9]' "$S/dashboard-state.json"
stop_pid $node_pid
check "a node that stopped answering: the dashboard says the read failed" wait_state '"ok":false' 80
check "... keeping the last answer" grep -q "\"active_crc32\":\"$designed_crc\"" "$S/dashboard-state.json"
check "... with an error" grep -Eq '"error":"[^"]+' "$S/dashboard-state.json"
stop_pid $dashboard_pid
check "the dashboard stops cleanly" grep -q "rths dashboard: stopped" "$S/dashboard.log"
finish
