#!/bin/sh
# The target checks must be able to fail: each is run on a doctored input that breaks exactly
# the property it guards, and must reject it.
#   checker_self_test.sh SCRIPTS_DIR RUN_DIR WORK_DIR IMAGE.elf OBJECT_DIR...
# RUN_DIR is target_qemu_run's output (a real, passing run); WORK_DIR a scratch directory;
# IMAGE.elf and its object directories are for the static stack check.
set -eu
scripts=$1
run=$2
work=$3
image=$4
shift 4
rm -rf "$work"
mkdir -p "$work"
failed=0
expect_rejected() {
  name=$1
  shift
  if "$@" >"$work/$name.log" 2>&1; then
    echo "FAIL: $name: the check accepted a broken input" >&2
    failed=1
  else
    echo "ok: $name rejected: $(grep -m1 -E 'FAIL|differs|forbidden|check_' "$work/$name.log" || true)"
  fi
}
doctor() {  # doctor NAME SED_EXPRESSION: a copy of the run with target.txt edited
  mkdir -p "$work/$1"
  cp "$run/host.txt" "$run/lab-run.txt" "$work/$1/"
  sed "$2" "$run/target.txt" >"$work/$1/target.txt"
  cmp -s "$run/target.txt" "$work/$1/target.txt" && { echo "checker_self_test: '$2' changed nothing" >&2; exit 1; }
  return 0
}

# The untouched run passes (otherwise the rejections below prove nothing).
"$scripts/check_host_agreement.sh" "$run" >/dev/null
"$scripts/check_timer_driven.sh" "$run" >/dev/null

doctor checksum 's/^history checksum: \(.*\)$/history checksum: 0\1/'
expect_rejected one_checksum_digit "$scripts/check_host_agreement.sh" "$work/checksum"
doctor peak 's/^peak command: /peak command: 1/'
expect_rejected one_peak_digit "$scripts/check_host_agreement.sh" "$work/peak"
mkdir -p "$work/lab_checksum"
cp "$run/host.txt" "$run/target.txt" "$work/lab_checksum/"
sed 's/^history checksum: \(.*\)$/history checksum: 0\1/' "$run/lab-run.txt" >"$work/lab_checksum/lab-run.txt"
expect_rejected lab_run_checksum "$scripts/check_host_agreement.sh" "$work/lab_checksum"
doctor busy_loop 's/^target: wfi_wakeups=.*/target: wfi_wakeups=0/'
expect_rejected no_wfi_wakeups "$scripts/check_timer_driven.sh" "$work/busy_loop"
doctor isr 's/^target: isr_entries=\([0-9]*\)/target: isr_entries=1\1/'
expect_rejected isr_count "$scripts/check_timer_driven.sh" "$work/isr"
doctor late_tick 's/^target: tick_start_error_max_counts_x1024=.*/target: tick_start_error_max_counts_x1024=1024/'
expect_rejected tick_one_count_late "$scripts/check_timer_driven.sh" "$work/late_tick"
doctor slow_rate 's/^target: first_to_last_tick_counts=\([0-9]*\)/target: first_to_last_tick_counts=\12/'
expect_rejected span_off "$scripts/check_timer_driven.sh" "$work/slow_rate"
doctor calibration 's/^target: calibration_counts=.*/target: calibration_counts=2500/'
expect_rejected instructions_per_count "$scripts/check_timer_driven.sh" "$work/calibration"
doctor slow_tick 's/^target: tick_counts_max=.*/target: tick_counts_max=320/'
"$scripts/check_timer_driven.sh" "$work/slow_tick" 60 >/dev/null  # 12 800 instructions: 52 %
expect_rejected tick_over_budget "$scripts/check_timer_driven.sh" "$work/slow_tick" 50
doctor half_rate 's/^target: fpgaio_centiseconds=.*/target: fpgaio_centiseconds=7998/'
expect_rejected virtual_clock_off "$scripts/check_timer_driven.sh" "$work/half_rate"

# The tolerance check (float and Q31 images): a history that differs only in its checksum is
# accepted; one whose rms tracking error is off by a factor 1.1 is not.
doctor other_bits 's/^history checksum: \(.*\)$/history checksum: 1\1/'
"$scripts/check_within_tolerance.sh" "$work/other_bits" test 1e-3 1e-3 1e-2 >/dev/null
doctor rms_off 's/^history checksum: \(.*\)$/history checksum: 1\1/; s/^rms tracking error: \([0-9.e-]*\)$/rms tracking error: 1.1*\1/'
awk -F': ' '/^rms tracking error: 1.1\*/ { printf "rms tracking error: %.9g\n", 1.1 * substr($2, 5); next } { print }' \
    "$work/rms_off/target.txt" >"$work/rms_off/target.scaled" && mv "$work/rms_off/target.scaled" "$work/rms_off/target.txt"
expect_rejected rms_outside_tolerance "$scripts/check_within_tolerance.sh" "$work/rms_off" test 1e-3 1e-3 1e-2

# The static stack bound must not be below what the image measured.
"$scripts/static_stack_depth.sh" "$image" "$run" "$@" >/dev/null
doctor deep_stack 's/^target: stack_used_run_bytes=.*/target: stack_used_run_bytes=60000/'
expect_rejected painted_deeper_than_static "$scripts/static_stack_depth.sh" "$image" "$work/deep_stack" "$@"

# An ELF that has the image's entry points but calls malloc.
cat >"$work/heap.c" <<'C'
#include <stdlib.h>
void reset_handler(void) {}
void systick_handler(void) {}
int main(void) { void* p = malloc(16); free(p); return p != 0; }
C
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -O1 --specs=nano.specs --specs=nosys.specs "$work/heap.c" -o "$work/heap.elf"
expect_rejected malloc_linked "$scripts/check_image_symbols.sh" "$work/heap.elf"

# One that calls exp (not correctly rounded: would break bit-exact agreement).
cat >"$work/libm.c" <<'C'
#include <math.h>
void reset_handler(void) {}
void systick_handler(void) {}
volatile double x = 1.5;
int main(void) { return exp(x) > 2.0; }
C
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -O1 --specs=nano.specs --specs=nosys.specs "$work/libm.c" -lm -o "$work/libm.elf"
expect_rejected exp_linked "$scripts/check_image_symbols.sh" "$work/libm.elf"
expect_rejected over_flash_budget "$scripts/check_image_symbols.sh" "$image" 65536
expect_rejected over_ram_budget "$scripts/check_image_symbols.sh" "$image" 131072 16384

exit $failed
