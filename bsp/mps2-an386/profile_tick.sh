#!/bin/sh
# Where one control tick's instructions go: runs IMAGE.elf under QEMU, stops at the entry of
# tick TICK's ControlTick::run_once() through the GDB stub, single-steps the whole tick and
# prints the instructions per function (exclusive: a soft-float helper counts for itself).
#   profile_tick.sh IMAGE.elf [TICK] [OUT_DIR]      (TICK default 3000, into the strong motion)
# QEMU emulates no cycle counter and no PMU; this is an instruction profile of one tick, the
# same instructions that `-icount` times (tests/target/check_timer_driven.sh). About 4 ms of
# wall time per instruction stepped: a 8 000-instruction tick takes half a minute.
set -eu
image=$1
tick=${2:-3000}
out=${3:-$(mktemp -d)}
mkdir -p "$out"
port=$((24000 + $$ % 20000))
qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0,sleep=off \
    -S -gdb tcp:127.0.0.1:$port -kernel "$image" >"$out/qemu.log" 2>&1 &
qemu=$!
trap 'kill $qemu 2>/dev/null || true' EXIT
sleep 1
run_once=$(arm-none-eabi-nm -C "$image" | sed -n 's/^[0-9a-f]* [TW] \(rths::ControlTick<.*>::run_once()\)$/\1/p' | head -n 1)
[ -n "$run_once" ] || { echo "profile_tick: no ControlTick::run_once in $image" >&2; exit 1; }
cat >"$out/profile.py" <<PYTHON
import gdb
gdb.execute("set pagination off")
gdb.execute("target remote 127.0.0.1:$port")
gdb.execute("break $run_once")
gdb.execute("ignore 1 $tick")
gdb.execute("continue")
return_address = int(gdb.parse_and_eval("\$lr")) & ~1
with open("$out/pcs.txt", "w") as pcs:
    for _ in range(200000):
        pc = int(gdb.parse_and_eval("\$pc"))
        if pc == return_address:
            break
        pcs.write("%x\\n" % pc)
        gdb.execute("stepi", to_string=True)
gdb.execute("kill")
PYTHON
timeout 900 gdb-multiarch -q -batch -x "$out/profile.py" "$image" >"$out/gdb.log" 2>&1 || true
[ -s "$out/pcs.txt" ] || { echo "profile_tick: no instructions recorded (see $out/gdb.log)" >&2; exit 1; }
arm-none-eabi-nm -C -n -S "$image" | awk 'NF >= 4 && ($3 == "T" || $3 == "t" || $3 == "W" || $3 == "w")' >"$out/symbols.txt"
# Each pc to the function whose [address, address + size) holds it; both files sorted by address.
sort "$out/pcs.txt" | awk -v symbols="$out/symbols.txt" '
  BEGIN {
    n = 0
    while ((getline line < symbols) > 0) {
      split(line, f, " "); n++; start[n] = f[1]; size[n] = f[2]
      name[n] = substr(line, index(line, f[4]))
    }
  }
  function hex(s,   i, c, v) { v = 0; s = tolower(s); for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c } return v }
  { pc = hex($1); lo = 1; hi = n; found = 0
    while (lo <= hi) { mid = int((lo + hi) / 2); if (hex(start[mid]) <= pc) { found = mid; lo = mid + 1 } else hi = mid - 1 }
    fn = (found > 0 && pc < hex(start[found]) + hex(size[found])) ? name[found] : "?"
    count[fn]++; total++ }
  END {
    printf "tick %s: %d instructions\n", "'"$tick"'", total
    for (fn in count) printf "%7d %5.1f%%  %s\n", count[fn], 100 * count[fn] / total, fn | "sort -rn"
  }'
