#!/bin/sh
# An image refuses, at boot, a test exported for the other controller arithmetic (a Q31 test in
# a floating-point image or the reverse): its host comparison would be of another computation.
#   check_arithmetic_refusal.sh IMAGE.elf RTHS OUT_DIR
# The exported constant kControllerArithmetic is flipped in a copy of the image, which is then
# sealed again exactly as the build seals (objcopy -O binary, `rths seal-image`, header back
# into the ELF), so that the image check passes and the refusal is the arithmetic's own. The
# copy must print the refusal, run no tick and exit with failure.
set -eu
image=$1
rths=$2
out=$3
mkdir -p "$out"
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }

address_hex=$(arm-none-eabi-nm "$image" | awk '$NF == "_ZN4rths6target21kControllerArithmeticE" { print $1 }')
[ -n "$address_hex" ] || { echo "check_arithmetic_refusal: no kControllerArithmetic in $image" >&2; exit 1; }
set -- $(arm-none-eabi-objdump -h "$image" | awk '$2 == ".text" { print $4, $6 }')
text_vma=$((0x$1))
text_offset=$((0x$2))
position=$((0x$address_hex - text_vma + text_offset))
other="$out/other-arithmetic.elf"
cp "$image" "$other"
original=$(od -An -tu1 -j $position -N1 "$image" | tr -d ' ')
[ "$original" -le 1 ] || { echo "check_arithmetic_refusal: kControllerArithmetic reads $original, not 0 or 1" >&2; exit 1; }
printf "$(printf '\\%03o' $((original ^ 1)))" | dd of="$other" bs=1 seek=$position conv=notrunc status=none
arm-none-eabi-objcopy -O binary "$other" "$out/other.unsealed.bin"
"$rths" seal-image "$out/other.unsealed.bin" "$out/other.header.bin" >/dev/null
arm-none-eabi-objcopy --update-section .image_header="$out/other.header.bin" "$other"

status=0
timeout 60 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -chardev file,id=console,path="$out/console.txt" \
    -semihosting-config enable=on,target=native,chardev=console -icount shift=0,sleep=off \
    -kernel "$other" >"$out/qemu.log" 2>&1 || status=$?
cat "$out/console.txt"
grep -q 'image check failed' "$out/console.txt" && fail "the resealed copy failed the image check: the test proves nothing"
grep -q '^target: the test was exported for .* controller arithmetic, this image computes in ' "$out/console.txt" ||
  fail "no refusal of the other arithmetic"
if grep -q '^ticks: ' "$out/console.txt"; then fail "the image ran ticks"; fi
[ "$status" -ne 0 ] || fail "the image exited with success"
[ $failed -eq 0 ] && echo "the image refused the test exported for the other arithmetic (exit status $status)"
exit $failed
