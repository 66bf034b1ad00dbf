#!/bin/sh
# Runs the Cortex-A53 image under qemu-system-aarch64 (virt, with the CTU CAN FD card on a CAN
# bus of its own: enumerated and started, no traffic) and the same test on the host:
#   run_a53_image.sh IMAGE.elf RTHS TEST.json OUT_DIR
# Writes OUT_DIR/target.txt (the image's console), host.txt (`rths target-summary`) and
# lab-run.txt (`rths run`), which tests/target/check_host_agreement.sh compares.
# -icount shift=0,sleep=off: one instruction per ns of virtual time, idle time skipped: the
# run's timing is a function of the image alone (deterministic).
set -eu
image=$1 rths=$2 test_file=$3 out=$4
mkdir -p "$out"
rm -rf "$out/target.txt" "$out/host.txt" "$out/lab-run.txt" "$out/lab-run"
status=0
timeout 150 qemu-system-aarch64 -M virt -cpu cortex-a53 -m 64M -display none -monitor none -serial none -nic none \
    -object can-bus,id=rths-can0 -object can-bus,id=rths-can1 -device ctucan_pci,canbus0=rths-can0,canbus1=rths-can1 \
    -chardev file,id=console,path="$out/target.txt" \
    -semihosting-config "enable=on,target=native,chardev=console,arg=$(basename "$image")" \
    -icount shift=0,sleep=off -kernel "$image" >"$out/qemu.log" 2>&1 || status=$?
if [ -s "$out/qemu.log" ]; then echo "--- QEMU's messages"; cat "$out/qemu.log"; echo "---"; fi
cat "$out/target.txt" 2>/dev/null || echo "run_a53_image: the image printed nothing"
if [ "$status" -ne 0 ]; then
  echo "run_a53_image: QEMU exited with status $status (124: timed out after 150 s)" >&2
  exit 1
fi
"$rths" target-summary "$test_file" >"$out/host.txt"
lab_status=0
"$rths" run "$test_file" --out "$out/lab-run" --no-plots >"$out/lab-run.txt" 2>"$out/lab-run.err" || lab_status=$?
echo "--- host: rths run $test_file (status $lab_status)"
cat "$out/lab-run.txt" "$out/lab-run.err"
