#!/bin/sh
# Runs an image under QEMU with words for its semihosting command line:
#   run_qemu.sh IMAGE.elf OUT_DIR MACHINE [ARGUMENT...]
# Writes OUT_DIR/target.txt (the image's console) and OUT_DIR/qemu.log (QEMU's own messages),
# prints the console, and fails when QEMU does. RTHS_QEMU_ICOUNT_SHIFT (environment, default 0)
# is the -icount shift; sleep=off as in run_target_image.sh.
set -eu
image=$1
out=$2
machine=$3
shift 3
mkdir -p "$out"
rm -f "$out/target.txt"
arguments=",arg=$(basename "$image")"  # argv[0]: the program's name
for a in "$@"; do arguments="$arguments,arg=$a"; done
status=0
timeout 150 qemu-system-arm -M "$machine" -nographic -monitor none -serial none \
    -chardev file,id=console,path="$out/target.txt" \
    -semihosting-config enable=on,target=native,chardev=console$arguments \
    -icount shift="${RTHS_QEMU_ICOUNT_SHIFT:-0}",sleep=off -kernel "$image" >"$out/qemu.log" 2>&1 || status=$?
if [ -s "$out/qemu.log" ]; then echo "--- QEMU's messages"; cat "$out/qemu.log"; echo "---"; fi
cat "$out/target.txt" 2>/dev/null || echo "run_qemu: the image printed nothing"
if [ "$status" -ne 0 ]; then
  echo "run_qemu: QEMU exited with status $status (124: timed out after 150 s)" >&2
  exit 1
fi
