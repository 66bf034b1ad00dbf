#!/bin/sh
# The flashing path of a lab, against QEMU's GDB stub: QEMU starts halted with empty memory,
# bsp/mps2-an386/flash_image.sh loads the ELF through the GDB remote protocol (as it would
# through OpenOCD), verifies every section, and starts it at the reset vector.
#  1. the sealed image: verified, runs, and prints the host's summary (same checksum);
#  2. a copy with one flipped byte in .text: still loads and verifies (the file itself is bad),
#     but the startup code refuses it (CRC mismatch), runs no tick and exits with failure;
#  3. a copy whose header was never sealed: refused the same way.
#   flash_through_gdb.sh IMAGE.elf FLASH_SCRIPT RUN_DIR   (RUN_DIR: target_qemu_run's, for host.txt)
set -eu
image=$1
flash=$2
run=$3
out="$run/flash"
mkdir -p "$out"
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }

# Starts QEMU halted with its GDB stub, flashes `$1` through it; QEMU's console to $2.
flash_and_run() {
  elf=$1
  console=$2
  attempt=0
  while :; do
    port=$((20000 + ($$ + attempt * 7919) % 30000))
    rm -f "$console"
    timeout 150 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -chardev file,id=console,path="$console" \
        -semihosting-config enable=on,target=native,chardev=console -icount shift=0,sleep=off \
        -S -gdb tcp:127.0.0.1:$port >"$console.qemu" 2>&1 &
    qemu=$!
    sleep 1
    if kill -0 $qemu 2>/dev/null; then break; fi
    wait $qemu || true
    attempt=$((attempt + 1))
    if [ $attempt -ge 5 ]; then echo "flash_through_gdb: QEMU did not start: $(cat "$console.qemu")" >&2; exit 1; fi
  done
  flash_status=0
  timeout 150 "$flash" "$elf" 127.0.0.1:$port run >"$console.gdb" 2>&1 || flash_status=$?
  qemu_status=0
  wait $qemu || qemu_status=$?
  echo "--- gdb ($elf)"; cat "$console.gdb"; echo "--- QEMU's messages"; cat "$console.qemu"
  echo "--- the image's console"; cat "$console" 2>/dev/null || true
}

# 1. The image as built.
flash_and_run "$image" "$out/sealed.txt"
grep -q '^flash_image: verified' "$out/sealed.txt.gdb" || fail "the sealed image did not verify"
if grep -q 'MIS-MATCHED' "$out/sealed.txt.gdb"; then fail "a section read back different"; fi
sections=$(grep -c ': matched\.' "$out/sealed.txt.gdb" || true)
[ "$sections" -ge 4 ] || fail "only $sections sections verified"
[ "$qemu_status" -eq 0 ] || fail "the flashed image exited with status $qemu_status"
grep -v '^target: ' "$out/sealed.txt" >"$out/sealed-summary.txt"
diff -u "$run/host.txt" "$out/sealed-summary.txt" || fail "the flashed image's summary differs from the host's"

# 2. One byte of code/constants flipped in the file that is flashed.
text_offset_hex=$(arm-none-eabi-objdump -h "$image" | awk '$2 == ".text" { print $6 }')
[ -n "$text_offset_hex" ] || { echo "flash_through_gdb: no .text in $image" >&2; exit 1; }
text_offset=$((0x$text_offset_hex))
cp "$image" "$out/corrupted.elf"
position=$((text_offset + 4096))
original=$(od -An -tu1 -j $position -N1 "$image" | tr -d ' ')
flipped=$(( original ^ 0x10 ))
printf "$(printf '\\%03o' $flipped)" | dd of="$out/corrupted.elf" bs=1 seek=$position conv=notrunc status=none
cmp -s "$image" "$out/corrupted.elf" && { echo "flash_through_gdb: the corruption did not change the file" >&2; exit 1; }
flash_and_run "$out/corrupted.elf" "$out/corrupted.txt"
grep -q '^flash_image: verified' "$out/corrupted.txt.gdb" || fail "the corrupted file did not load (it should load: it is the file that is bad)"
grep -q 'target: image check failed: CRC mismatch' "$out/corrupted.txt" || fail "the corrupted image was not refused with a CRC message"
grep -q 'outputs held safe' "$out/corrupted.txt" || fail "the refusal does not say the outputs are held safe"
if grep -q '^ticks: ' "$out/corrupted.txt"; then fail "the corrupted image ran ticks"; fi
[ "$qemu_status" -ne 0 ] || fail "the corrupted image exited with success"

# 3. A header that was never sealed (length and CRC zero, as the link leaves it).
cp "$image" "$out/unsealed.elf"
# The header as the link leaves it (bsp/mps2-an386/image_header.hpp, version 2, 56 bytes): magic,
# version, size, length 0, CRC 0, then the producer text (zeros will do: the length fails first).
{ printf 'RTHI\002\000\070\000\000\000\000\000\000\000\000\000'; head -c 40 /dev/zero; } >"$out/unsealed-header.bin"
arm-none-eabi-objcopy --update-section .image_header="$out/unsealed-header.bin" "$out/unsealed.elf"
flash_and_run "$out/unsealed.elf" "$out/unsealed.txt"
grep -q 'target: image check failed: the image was never sealed' "$out/unsealed.txt" || fail "the unsealed image was not refused"
[ "$qemu_status" -ne 0 ] || fail "the unsealed image exited with success"

[ $failed -eq 0 ] && echo "flashing through the GDB stub: sealed image verified and ran (host checksum), corrupted and unsealed images refused at boot"
exit $failed
