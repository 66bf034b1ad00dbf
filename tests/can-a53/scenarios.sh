#!/bin/bash
# The A53 image's CAN scenarios, inside the UML guest (guest_init.sh): QEMU runs the bare-metal
# Cortex-A53 image (bsp/qemu-virt-a53) with the CTU CAN FD card bridged to vcan0, and the host
# tools talk to it over real SocketCAN. QEMU starts once for the run and once more for the
# power cut. Each scenario writes $RTHS_SESSION_DIR/<name>.result (PASS, or FAIL: and what
# failed); every log, the QEMU consoles and the candump logs stay in the session directory.
#
#  1 a53_classic_upload  during the test: rths upload (classic CAN) of a bumpless set; the tick
#                        takes it at a tick boundary, bumpless, then runs the new controller's law
#  2 a53_fd_upload       the same over CAN FD with bit-rate switch (MAX_CTO 64), same QEMU
#  3 a53_status          rths status reads the state and the active set
#    (upload time and bus efficiency from the candump logs: check_bus_time.sh on the host, where
#    rths starts in a moment; inside UML each start of the 200 MB binary takes seconds)
#  5 a53_relay_faults    drop / duplicate / corrupt / reorder between tool and image: an upload
#                        completes or changes nothing; never a partial or corrupt set active
#  6 a53_power_cut       QEMU killed mid-upload, restarted on the same file-backed flash: it
#                        boots the last good set
#  7 a53_tick_jitter     the tick's start latency with bus traffic (run 1) and without (run 2)
S=$RTHS_SESSION_DIR R=$RTHS_BIN T=$RTHS_TOOLS IMAGE=$RTHS_A53_IMAGE
cd "$S" || exit 1

fail=""
check() {
  local what=$1; shift
  if ! "$@" >> "$S/$scenario.log" 2>&1; then fail="${fail:+$fail; }$what"; echo "check failed: $what" >> "$S/$scenario.log"; fi
}
begin() { scenario=$1; fail=""; : > "$S/$scenario.log"; echo "$(date +%T) == $scenario"; }
finish() {
  if [ -z "$fail" ]; then echo PASS > "$S/$scenario.result"; else echo "FAIL: $fail" > "$S/$scenario.result"; fi
  echo "$(date +%T) == $scenario: $(cat "$S/$scenario.result")"
}
image_crc() { printf "0x%08x" "0x$(od -An -tx4 -j2696 -N4 "$1" | tr -d ' ')"; }
wait_for() {  # wait_for FILE PATTERN [TENTHS]
  local tries=${3:-100}
  while [ $tries -gt 0 ]; do grep -q -- "$2" "$1" 2>/dev/null && return 0; sleep 0.1; tries=$((tries - 1)); done
  echo "timed out waiting for '$2' in $1"; return 1
}
stop_pid() {
  kill -TERM "$1" 2>/dev/null
  local tries=30
  while kill -0 "$1" 2>/dev/null && [ $tries -gt 0 ]; do sleep 0.1; tries=$((tries - 1)); done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}
# start_qemu NAME IMAGE-ARGUMENTS...: the image on vcan0 with the flash file $S/store.flash;
# sets qemu_pid; NAME.console is the image's console. -icount shift=2 and the image's `spin`:
# virtual time advances 4 ns per instruction and only with instructions (the core never idles),
# so a stalled host (a loaded 2-core machine, UML) slows the run down but never makes virtual
# time jump: no tick is missed for the host's sake. (With WFI, QEMU lets virtual time follow
# the host's clock while idle, and every host stall showed as missed ticks: the watchdog
# tripped the first session at tick 1.) The tick's cost in virtual time is 4x an A53 at 1 GHz.
start_qemu() {
  local name=$1; shift
  local args=""
  for a in "$@"; do args="$args,arg=$a"; done
  qemu-system-aarch64 -M virt -cpu cortex-a53 -m 64M -display none -monitor none -serial none -nic none \
    -object can-bus,id=rths-can0 -object can-bus,id=rths-can1 \
    -object can-host-socketcan,id=rths-host0,if=vcan0,canbus=rths-can0 \
    -device ctucan_pci,canbus0=rths-can0,canbus1=rths-can1 \
    -drive if=pflash,unit=1,format=raw,file="$S/store.flash" \
    -chardev file,id=console,path="$S/$name.console" \
    -semihosting-config "enable=on,target=native,chardev=console,arg=rths-qemu-virt-a53.elf$args" \
    -icount shift=2 -kernel "$IMAGE" > "$S/$name.qemu.log" 2>&1 &
  qemu_pid=$!
  wait_for "$S/$name.console" "^target: xcp: serving" 900
}
upload() {  # upload NAME ARGS...: rths upload, sets rc
  local name=$1; shift
  timeout 200 "$R" upload "$@" > "$S/$name.out" 2> "$S/$name.err"
  rc=$?
  echo "rths upload $* -> exit $rc" >> "$S/$scenario.log"
  cat "$S/$name.err" >> "$S/$scenario.log"
}
active_crc() { "$R" status --iface "${1:-vcan0}" --timeout-ms 1000 2>&1 | sed -n 's/^active set: crc \(0x[0-9A-Fa-f]*\).*/\1/p' | tr 'A-F' 'a-f'; }
start_relay() {  # start_relay NAME OPTIONS...: the tool on vcan1, the image on vcan0
  local name=$1; shift
  "$T/can_fault_relay" --master vcan1 --node vcan0 "$@" > "$S/$name.relay.log" 2>&1 &
  relay_pid=$!
  wait_for "$S/$name.relay.log" "relay:"
}
# check_switch CONSOLE DESIGN_ID ALPHA: the window printed around the tick that took the set.
# At that tick s the bumpless set continues the command: c(s) = c(s-1) + a (d(s) - d(s-1))
# (tests/can/tick_switch_test.cpp), unless that step exceeds the safety supervisor's command
# rate limit, L = max_command_rate / rate = 6.144 in/s / 1024 = 0.006 in a tick (the thesis
# rig): then the step is exactly L (the supervisor clips it, "indicate" only, no trip) and the
# anti-windup carries the clipped command into the next tick. After it the command is the
# linear inverse law c(k) = a d(k) - (a-1) d(k-1) (from s+1, or s+2 after a clipped step);
# 1e-9 in, the host test's tolerance. Before the switch that law does not hold (the previous
# controller ran): at least one residual above 1e-6 in.
check_switch() {
  awk -v id="$2" -v a="$3" -v L=0.006 '
    function abs(x) { return x < 0 ? -x : x }
    $0 ~ "^target: switch tick=[0-9]+ design_id=" id "$" { split($3, t, "="); s = t[2]; n = 0; grab = 1; next }
    grab && /^target: switch_record / {
      split($3, k, "="); split($4, d, "="); split($5, c, "=");
      tk[n] = k[2]; dd[n] = d[2] + 0; cc[n] = c[2] + 0; n++; if (n == 17) grab = 0; next }
    END {
      if (n != 17) { print "no complete switch window for design_id " id " (" n " records)"; exit 1 }
      if (tk[8] != s) { print "the window is not centred on the switch tick " s; exit 1 }
      for (i = 1; i < 17; i++) if (tk[i] != tk[i-1] + 1) { print "ticks not consecutive at " tk[i]; exit 1 }
      want = a * (dd[8] - dd[7]); step = cc[8] - cc[7]; first_law = 9; how = "bumpless"
      if (abs(want) > L) {
        if (abs(abs(step) - L) > 1e-9 || step * want < 0) { print "tick " s ": bumpless step " want " exceeds the rate limit but the command moved " step; exit 1 }
        first_law = 10; how = "bumpless, step clipped to the rate limit"
      } else if (abs(step - want) > 1e-9) { print "not bumpless at tick " s ": step " step ", expected " want; exit 1 }
      # After the switch the same rate limit applies at every tick: where the law asks for a step
      # beyond L the command moves exactly L, and the law holds again from the tick after next.
      for (i = first_law; i < 17; i++) { law = a * dd[i] - (a - 1) * dd[i-1]; want = law - cc[i-1]; step = cc[i] - cc[i-1]
        if (abs(want) > L) {
          if (abs(abs(step) - L) > 1e-9 || step * want < 0) { print "tick " tk[i] ": the law asks for a step " want " beyond the rate limit but the command moved " step; exit 1 }
          clipped++; i++; continue }
        r = abs(cc[i] - law)
        if (r > 1e-9) { print "tick " tk[i] " after the switch does not follow alpha " a ": residual " r; exit 1 } }
      worst = 0
      for (i = 1; i < 8; i++) { r = abs(cc[i] - (a * dd[i] - (a - 1) * dd[i-1])); if (r > worst) worst = r }
      if (worst <= 1e-6) { print "before the switch the command already followed alpha " a " (worst residual " worst ")"; exit 1 }
      printf "switch at tick %d to alpha %s: %s, the new law after it (%d later steps clipped to the rate limit), the old one before (residual %.3g in)\n", s, a, how, clipped, worst
    }' "$1"
}

echo "$(date +%T) session start"
# The uploaded sets are linear inverse laws that keep run 1's test (the thesis worst case, w = 5 Hz)
# stable to its end, so the state rths status reads is a running test, whenever status comes.
# On the host board (rths run, thesis-linear-inverse-5hz.json with its alpha changed) alpha 15-20
# are stable (NRMS 0.076-0.138, over-compensated from 16: lead), 13 is marginal (NRMS 0.45) and
# 12 trips on the force limit. The session once used 13 and 12: run 1 then tripped on the force
# limit about 6 400 ticks after the FD set, and a53_status raced that trip.
for spec in "classic 16 0x16" "brs 15 0x15" "relay1 17 0x17" "relay2 18 0x18" "cut 19 0x19"; do
  set -- $spec
  "$T/can_make_image" "$S/$1.img" --alpha "$2" --design-id "$3" --bumpless
done
truncate -s 64M "$S/store.flash"   # QEMU's virt flash is 64 MiB; a fresh one holds no set

# ---- run 1: the thesis's worst case (30 s of it), uploads while it runs ------------------------
begin a53_classic_upload
start_qemu run1 ticks=40960 serve spin
run1_pid=$qemu_pid
check "the image found and started the CTU CAN FD card" grep -q "^target: can: ctucanfd core 0 at 0x.*: ok, version 2.2" "$S/run1.console"
check "a fresh flash: the image runs the test's own set" grep -q "^target: boot: no stored set in flash" "$S/run1.console"
candump -L -r 4194304 vcan0 > "$S/classic.candump" &
candump_pid=$!
sleep 1
upload classic --iface vcan0 --timeout-ms 1000 "$S/classic.img"
sleep 0.2
stop_pid $candump_pid
check "classic upload exits 0" test "$rc" = 0
check "classic: read back" grep -q "^read back: ok (2704 bytes match)" "$S/classic.err"
check "classic: connect MAX_CTO 8" grep -q "^connect: ok (MAX_CTO 8" "$S/classic.err"
check "the tick took the set during the run" wait_for "$S/run1.console" "^target: switch tick=[0-9]* design_id=0x00000016$" 100
check "the switch in the history: bumpless, then alpha 16's law" check_switch "$S/run1.console" 0x00000016 16
check "candump: the log is complete (>= 451 data frames)" test "$(grep -cE ' 7F0#(F0|EF)' "$S/classic.candump")" -ge 451
check "candump: the image's classic answers" grep -q " 7F1#FF" "$S/classic.candump"
finish

begin a53_fd_upload
candump -L -r 4194304 vcan0 > "$S/brs.candump" &
candump_pid=$!
sleep 1
upload brs --iface vcan0 --timeout-ms 1000 --fd --brs "$S/brs.img"
sleep 0.2
stop_pid $candump_pid
check "FD upload exits 0" test "$rc" = 0
check "FD: connect MAX_CTO 64" grep -q "^connect: ok (MAX_CTO 64" "$S/brs.err"
check "FD: read back" grep -q "^read back: ok (2704 bytes match)" "$S/brs.err"
check "the tick took the FD set during the run" wait_for "$S/run1.console" "^target: switch tick=[0-9]* design_id=0x00000015$" 100
check "the switch in the history: bumpless, then alpha 15's law" check_switch "$S/run1.console" 0x00000015 15
# A full DOWNLOAD_NEXT in a CAN FD frame with BRS (flags bit 0), and the image's FD answers.
check "candump: 64-byte DOWNLOAD_NEXT frames with BRS" grep -Eq " 7F0##[13579BDF]EF[0-9A-F]{126}$" "$S/brs.candump"
check "candump: the log is complete (>= 44 data frames)" test "$(grep -cE " 7F0##.(F0|EF)" "$S/brs.candump")" -ge 44
check "candump: the image's CAN FD answers with BRS" grep -Eq " 7F1##[13579BDF]FF" "$S/brs.candump"
finish

begin a53_status
"$R" status --iface vcan0 --timeout-ms 1000 > "$S/status-run1.out" 2>&1
cat "$S/status-run1.out" >> "$S/a53_status.log"
check "status shows the FD set active" grep -qi "^active set: crc $(image_crc "$S/brs.img")" "$S/status-run1.out"
check "status says a test runs" grep -q "^test running: yes" "$S/status-run1.out"
finish

# ---- faults between the tool (vcan1) and the image (vcan0) -------------------------------------
begin a53_relay_faults
before=$(image_crc "$S/brs.img")   # the FD upload's set, active since (a53_status read it)
image="$S/relay1.img"
start_relay faults-1 --drop 0.01 --duplicate 0.01 --reorder 0.01 --corrupt 0.01 --seed 1
# 1.5 s a command: the activation answers only after the set is in flash (0.6 s in UML).
upload relay1 --iface vcan1 --timeout-ms 1500 --retries 10 --total-timeout-s 150 "$image"
stop_pid $relay_pid
cat "$S/faults-1.relay.log" >> "$S/a53_relay_faults.log"
after=$(active_crc)
echo "faults: exit $rc, active before $before, after $after, image $(image_crc "$image")" >> "$S/a53_relay_faults.log"
check "the relay did inject faults" grep -Eq "dropped [1-9]|corrupted [1-9]" "$S/faults-1.relay.log"
check "the active set is the old one or exactly the new one, never another" \
  sh -c "[ '$after' = '$before' ] || [ '$after' = '$(image_crc "$image")' ]"
if [ "$rc" = 0 ]; then
  check "a completed upload made the new set active" test "$after" = "$(image_crc "$image")"
elif [ "$after" != "$before" ]; then
  # No answer to the activation (the tool cannot tell), but the image took the whole set:
  # allowed only when the tool had verified the download and so went on to activate it.
  check "the new set is active only after the tool verified it and asked for it" grep -q "^checksum: ok" "$S/relay1.err"
fi
# Everything corrupted on the way: the download never verifies, nothing new becomes active.
before=$after
start_relay corrupt-all --corrupt 1.0 --seed 5
upload corrupt_all --iface vcan1 --timeout-ms 1000 --retries 1 --total-timeout-s 30 "$S/cut.img"
stop_pid $relay_pid
check "all frames corrupted: the upload fails" test "$rc" != 0
check "all frames corrupted: the active set is unchanged" test "$(active_crc)" = "$before"
check "the image never took the corrupted set" sh -c "! grep -q 'design_id[= ]0x00000019' '$S/run1.console'"
finish

# ---- run 1's report (the tick with bus traffic), then the power cut ----------------------------
check_run1_report() { wait_for "$S/run1.console" "^target: run over" 1800; }
begin a53_power_cut
check "run 1 ended and reported" check_run1_report
last_good=$(active_crc)
echo "last good set before the cut: $last_good" >> "$S/a53_power_cut.log"
# 20 ms a frame in the relay: the download takes about 9 s (451 frames), so the cut lands in it
# even when polling the tool's progress is slow on a loaded machine (each block's answer comes
# about 0.9 s after its last frame is sent: 3 s a command).
start_relay slow --delay-ms 20 --seed 1
"$R" upload --iface vcan1 --timeout-ms 3000 "$S/cut.img" > "$S/cut.out" 2> "$S/cut.err" &
tool_pid=$!
wait_for "$S/cut.err" "^download: [0-9]*/2704" 1800
echo "cut at: $(grep '^download:' "$S/cut.err" | tail -1)" >> "$S/a53_power_cut.log"
kill -KILL $run1_pid     # the power cut: QEMU gone mid-download
wait $run1_pid 2>/dev/null
wait $tool_pid
rc=$?
stop_pid $relay_pid
cat "$S/cut.err" >> "$S/a53_power_cut.log"
check "the tool fails (no answer, exit 4)" test "$rc" = 4
start_qemu run2 ticks=5120 serve spin
run2_pid=$qemu_pid
check "after the restart the image boots the last good set from flash" \
  grep -qi "^target: boot: stored set from flash (slot [01]): design_id 0x[0-9a-f]* crc $last_good$" "$S/run2.console"
check "run 2 ended and reported" wait_for "$S/run2.console" "^target: run over" 900
"$R" status --iface vcan0 --timeout-ms 1000 > "$S/status-run2.out" 2>&1
cat "$S/status-run2.out" >> "$S/a53_power_cut.log"
check "status after the restart: the last good set" grep -qi "^active set: crc $last_good" "$S/status-run2.out"
check "status after the restart: booted from the persisted set" grep -q "^boot source: persisted set" "$S/status-run2.out"
stop_pid $run2_pid
finish

begin a53_tick_jitter
for run in run1 run2; do
  for name in isr_entries tick_latency_min_counts tick_latency_max_counts tick_latency_mean_counts tick_counts_max can_interrupts can_frames_received wfi_wakeups; do
    echo "$run $name=$(sed -n "s/^target: $name=//p" "$S/$run.console")"
  done
done > "$S/tick-jitter.txt"
cat "$S/tick-jitter.txt" >> "$S/a53_tick_jitter.log"
check "run 1 ran every tick in the interrupt" test "$(sed -n 's/^target: isr_entries=//p' "$S/run1.console")" = 40960
check "run 2 ran every tick in the interrupt" test "$(sed -n 's/^target: isr_entries=//p' "$S/run2.console")" = 5120
check "run 1 had bus traffic during its ticks" test "$(sed -n 's/^target: can_frames_received=//p' "$S/run1.console")" -gt 400
check "run 2 had none" test "$(sed -n 's/^target: can_frames_received=//p' "$S/run2.console")" = 0
# The tick watchdog saw every tick on time in both runs, and run 1's test, under the uploaded
# sets, ran to its end without a trip (it did trip on the force limit when the sets were alpha 13
# and 12, under-compensated; see the sets above).
check "run 1: the test ran to its end under the uploaded sets, no trip" grep -q '^target: trip_cause=none$' "$S/run1.console"
for run in run1 run2; do
  check "$run: no missed tick" grep -q '^target: watchdog_missed_ticks=0$' "$S/$run.console"
  check "$run: no tick overran its period" grep -q '^target: watchdog_overruns=0$' "$S/$run.console"
done
finish
echo "$(date +%T) session end"
