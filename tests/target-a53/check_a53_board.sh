#!/bin/sh
# The A53 board did its own bring-up and the generic timer drove the run:
#  - PCI: the host bridge (1b36:0008) and the CTU CAN FD card (1760:ff00) found on bus 0, the
#    card's BAR0 (32 KiB) and BAR1 (64 KiB) placed inside the 32-bit MMIO window
#    0x10000000-0x3efeffff, naturally aligned and not overlapping;
#  - the controller answered (DEVICE_ID 0xCAFD, version 2.2) and its bit timing was computed
#    (1 Mbit/s nominal, 2 Mbit/s data at 100 MHz; QEMU does not keep it, which the image says);
#  - every tick ran in the timer interrupt (ISR entries = ticks of the host's run) and the main
#    loop slept in WFI before each (wake-ups = ticks: no CAN traffic here), no other interrupt;
#  - no tick started before its ideal instant k / rate on the system counter (by more than the
#    rounding of the fractional period, one count of 16 ns at 62.5 MHz), none more than
#    kLate = 8 counts (128 ns, 0.013 % of the 976.6 us period) after it, and the first-to-last
#    span is (ticks - 1) / rate within one count: the grid does not drift. Late bound: QEMU's
#    icount warp out of WFI wakes the core on time in an idle run (measured 0 counts late in 4
#    of 4 runs) but up to 3 counts late in one run of four on a loaded machine.
#   check_a53_board.sh RUN_DIR
set -eu
run=$1
file="$run/target.txt"
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }
value() { sed -n "s/^target: $1=//p" "$file"; }
grep -q '^target: pci 00:00\.0 1b36:0008$' "$file" || fail "no host bridge 1b36:0008 at 00:00.0"
card=$(grep '^target: pci .* 1760:ff00 ' "$file" || true)
[ -n "$card" ] || fail "no CTU CAN FD card (1760:ff00) on the PCI bus"
bar0=$(echo "$card" | sed -n 's/.* bar0=0x\([0-9a-f]*\)\/\([0-9]*\).*/\1 \2/p')
bar1=$(echo "$card" | sed -n 's/.* bar1=0x\([0-9a-f]*\)\/\([0-9]*\).*/\1 \2/p')
check_bar() {  # NAME "HEX SIZE" EXPECTED_SIZE
  set -- "$1" $2 "$3"
  [ "$#" = 4 ] || { fail "$1 not assigned"; return; }
  address=$((0x$2)); size=$3
  [ "$size" = "$4" ] || fail "$1 size $size, expected $4"
  [ $((address % size)) = 0 ] || fail "$1 at $address is not aligned to its size $size"
  [ "$address" -ge $((0x10000000)) ] && [ $((address + size)) -le $((0x3eff0000)) ] || fail "$1 outside the MMIO window"
}
check_bar BAR0 "$bar0" 32768
check_bar BAR1 "$bar1" 65536
if [ -n "$bar0" ] && [ -n "$bar1" ]; then
  set -- $bar0 $bar1
  a0=$((0x$1)) s0=$2 a1=$((0x$3)) s1=$4
  [ $((a0 + s0)) -le "$a1" ] || [ $((a1 + s1)) -le "$a0" ] || fail "BAR0 and BAR1 overlap"
fi
grep -q '^target: can: ctucanfd core 0 at 0x.*: ok, version 2\.2, ' "$file" || fail "the CTU CAN FD core did not start (DEVICE_ID / version)"
grep -q "BTR 0x600995ac BTR_FD 0x3008ca96" "$file" || fail "bit timing registers not as computed for 1 / 2 Mbit/s at 100 MHz"
ticks=$(sed -n 's/^ticks: \([0-9]*\) .*/\1/p' "$file")
rate=$(sed -n 's/^ticks: [0-9]* (.* s at \([0-9]*\) Hz)$/\1/p' "$file")
host_ticks=$(sed -n 's/^ticks: \([0-9]*\) .*/\1/p' "$run/host.txt")
[ -n "$ticks" ] && [ "$ticks" -gt 0 ] && [ "$ticks" = "$host_ticks" ] || fail "ticks: target '$ticks', host '$host_ticks'"
[ "$(value isr_entries)" = "$ticks" ] || fail "ISR entries $(value isr_entries) != ticks $ticks"
[ "$(value wfi_wakeups)" = "$ticks" ] || fail "WFI wake-ups $(value wfi_wakeups) != ticks $ticks"
[ "$(value unexpected_interrupts)" = 0 ] || fail "unexpected interrupts: $(value unexpected_interrupts)"
clock=$(value clock_hz)
[ "$clock" = 62500000 ] || fail "counter frequency $clock Hz, expected QEMU's 62.5 MHz"
earliest=$(value tick_start_error_min_counts_x1024)
latest=$(value tick_start_error_max_counts_x1024)
[ "$earliest" -gt -1024 ] || fail "a tick started $earliest/1024 counts before its ideal instant (bound: one count)"
[ "$latest" -le $((8 * 1024)) ] || fail "a tick started $latest/1024 counts after its ideal instant (bound: 8 counts)"
span=$(value first_to_last_tick_counts)
span_error=$(awk -v s="$span" -v n="$ticks" -v r="$rate" -v c="$clock" 'BEGIN { printf "%.0f", s * r - (n - 1) * c }')
[ "$span_error" -gt "-$rate" ] && [ "$span_error" -lt "$rate" ] || fail "first-to-last span $span counts is $span_error/$rate counts off"
[ "$failed" = 0 ] || exit 1
echo "A53 board: PCI enumerated and placed ($card), $ticks ticks from the generic timer through the GIC, start error $earliest..$latest /1024 counts of 16 ns"
