#!/bin/sh
# The image links no heap and no exception machinery: no malloc/free/realloc/calloc (or their
# newlib _r forms), no operator new/delete, no __cxa_* (exceptions, guards, atexit), no _sbrk,
# no unwinder personality. Prints flash and RAM use and holds them to budgets:
#   check_image_symbols.sh IMAGE.elf [FIRMWARE_FLASH_BUDGET [FIRMWARE_RAM_BUDGET [GROUND_MOTION_BUFFER]]]   (bytes)
# The budgets are for what a lab's part must hold besides the test's record: flash without the
# exported ground-motion samples (kGroundAcceleration), RAM without the ground-motion buffer
# and the stack (the stack has its own budget, check_timer_driven.sh). Defaults 128 KiB and
# 64 KiB: a common Cortex-M4F/M7 part has 512 KiB-2 MiB of flash and 128-512 KiB of RAM, and
# the 512 KiB ground-motion buffer is a replay-board choice, sized down on such a part.
set -eu
image=$1
flash_budget=${2:-131072}
ram_budget=${3:-65536}
# RTHS_MAX_GROUND_MOTION_SAMPLES (65 536) of rths::real: 524 288 bytes in double, 262 144 in float.
buffer_bytes=${4:-524288}
symbols=$(arm-none-eabi-nm "$image" | awk '{ print $NF }')
# The check must see the image's own symbols, or it proves nothing.
for expected in reset_handler systick_handler main; do
  echo "$symbols" | grep -qx "$expected" || { echo "check_image_symbols: '$expected' not in $image: not the image?" >&2; exit 1; }
done
forbidden=$(echo "$symbols" | grep -E '^_*(malloc|free|realloc|calloc|memalign|sbrk)(_r)?$|^_Zn[wa]|^_Zd[la]|^__cxa_|^__gxx_personality|^_Unwind_(Raise|Resume)' || true)
if [ -n "$forbidden" ]; then
  echo "check_image_symbols: the image links forbidden symbols:" >&2
  echo "$forbidden" >&2
  exit 1
fi
echo "no heap, operator new/delete, __cxa_* or unwinder symbols among $(echo "$symbols" | wc -l) symbols"
# Host and target agree bit for bit only while every libm function in the image is one that
# IEEE 754 requires to be correctly rounded (sqrt); newlib's and glibc's transcendental
# functions differ in the last bit.
libm=$(echo "$symbols" | grep -E '^(__ieee754_)?(exp|exp2|expm1|pow|log|log2|log10|log1p|sin|cos|tan|sinh|cosh|tanh|asin|acos|atan|atan2|cbrt|hypot|fmod|erf|erfc|lgamma|tgamma|sincos)f?$' || true)
if [ -n "$libm" ]; then
  echo "check_image_symbols: the image links libm functions that are not correctly rounded (host and target would differ):" >&2
  echo "$libm" >&2
  exit 1
fi
echo "libm: only $(echo "$symbols" | grep -E '^(__ieee754_)?sqrtf?$' | tr '\n' ' ')(correctly rounded)"
record_hex=$(arm-none-eabi-nm -S "$image" | awk '$NF == "_ZN4rths6target19kGroundAccelerationE" { print $2 }')
[ -n "$record_hex" ] || { echo "check_image_symbols: no kGroundAcceleration in $image" >&2; exit 1; }
record_bytes=$((0x$record_hex))
arm-none-eabi-size -A "$image" | awk -v record="$record_bytes" -v flash_budget="$flash_budget" -v ram_budget="$ram_budget" -v buffer="$buffer_bytes" '
  $1 == ".isr_vector" || $1 == ".text" || $1 == ".ARM.exidx" || $1 == ".ARM.extab" || $1 == ".init_array" { flash += $2 }
  $1 == ".data" { flash += $2; ram += $2 }
  $1 == ".bss" { ram += $2; bss = $2 }
  $1 == ".stack" { ram += $2; stack = $2 }
  END {
    printf "flash: %d bytes (%.1f KiB of 4096 KiB), of which the exported ground motion %d\n", flash, flash / 1024, record
    printf "RAM: %d bytes (%.1f KiB of 4096 KiB), of which .bss %d (ground-motion buffer %d), stack %d\n", ram, ram / 1024, bss, buffer, stack
    firmware_flash = flash - record; firmware_ram = ram - buffer - stack
    printf "firmware: flash %d of a %d budget, RAM %d of a %d budget\n", firmware_flash, flash_budget, firmware_ram, ram_budget
    if (firmware_flash > flash_budget || firmware_ram > ram_budget) { print "FAIL: over the flash or RAM budget"; exit 1 }
  }'
