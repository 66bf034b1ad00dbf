#!/bin/sh
# Runs the image under QEMU and the same test on the host: IMAGE.elf RTHS TEST.json OUT_DIR [MACHINE]
# (MACHINE: QEMU's board, mps2-an386 unless given; the AN500 variant runs on mps2-an500.)
# Writes OUT_DIR/target.txt (the image's console), OUT_DIR/host.txt (`rths target-summary`:
# the host emulation printed as the image prints) and OUT_DIR/lab-run.txt (`rths run`, the
# lab's command, whose history checksum must be the same).
#
# -icount shift=0: virtual time advances 1 ns per instruction, so the run's timing is a pure
# function of the image (deterministic). sleep=off: while the core sleeps in WFI, virtual
# time jumps to the next timer event instead of following the wall clock.
# Environment: RTHS_QEMU_ICOUNT_SHIFT (default 0: 1 ns per instruction) for the FreeRTOS images,
# whose cores never sleep (see docs/target.md, "FreeRTOS images"); RTHS_IMAGE_ARGUMENTS, words
# for the image's semihosting command line (bsp/mps2-an386/image_arguments.hpp).
set -eu
image=$1
rths=$2
test_file=$3
out=$4
machine=${5:-mps2-an386}
mkdir -p "$out"
rm -rf "$out/target.txt" "$out/host.txt" "$out/lab-run.txt" "$out/lab-run"
status=0
# The image's console (semihosting) goes to its own file, QEMU's own messages to another, so
# that a QEMU warning can never be mistaken for a line of the summary.
timeout 150 qemu-system-arm -M "$machine" -nographic -monitor none -serial none \
    -chardev file,id=console,path="$out/target.txt" \
    -semihosting-config "enable=on,target=native,chardev=console,arg=$(basename "$image")$(for a in ${RTHS_IMAGE_ARGUMENTS:-}; do printf ',arg=%s' "$a"; done)" \
    -icount shift="${RTHS_QEMU_ICOUNT_SHIFT:-0}",sleep=off \
    -kernel "$image" >"$out/qemu.log" 2>&1 || status=$?
if [ -s "$out/qemu.log" ]; then echo "--- QEMU's messages"; cat "$out/qemu.log"; echo "---"; fi
cat "$out/target.txt" 2>/dev/null || echo "run_target_image: the image printed nothing"
if [ "$status" -ne 0 ]; then
  echo "run_target_image: QEMU exited with status $status (124: timed out after 150 s)" >&2
  exit 1
fi
"$rths" target-summary "$test_file" >"$out/host.txt"
echo "--- host: rths target-summary $test_file"
cat "$out/host.txt"
lab_status=0
"$rths" run "$test_file" --out "$out/lab-run" --no-plots >"$out/lab-run.txt" 2>"$out/lab-run.err" || lab_status=$?
echo "--- host: rths run $test_file (status $lab_status)"
cat "$out/lab-run.txt" "$out/lab-run.err"
