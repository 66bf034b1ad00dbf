#!/bin/sh
# An image whose arithmetic differs from the host's double (float, or the Q31 controller)
# against the host's double run of the same test:
#   RUN_DIR ARITHMETIC PEAKS_TOLERANCE RMS_TOLERANCE PEAK_TRACKING_TOLERANCE [DOUBLE_SUMMARY]
# (DOUBLE_SUMMARY: the host's double summary when RUN_DIR/host.txt is not it, e.g. for the Q31
# image, whose host.txt is the host's Q31 run.)
# It cannot be bit-exact, so each summary value must stay within a relative tolerance of the
# double result (the peaks of desired/measured displacement, force and command; the rms
# tracking error; the peak tracking error, one sample's maximum and the most sensitive), and
# ticks, safety state and header lines must be equal. The history checksum must differ: if
# it did not, the variant would not really be computing in ARITHMETIC.
# The tolerances and what was measured are stated where the test is registered
# (tests/target/CMakeLists.txt) and in docs/target.md.
set -eu
run=$1
arithmetic=$2
peaks_tolerance=$3
rms_tolerance=$4
peak_tracking_tolerance=$5
host=${6:-"$run/host.txt"}
target="$run/target.txt"
failed=0
fail() { echo "FAIL: $*" >&2; failed=1; }
field() { sed -n "s/^$1: //p" "$2"; }

for name in test structure "ground motion" ticks safety; do
  [ "$(field "$name" "$host")" = "$(field "$name" "$target")" ] || fail "$name differs: '$(field "$name" "$host")' vs '$(field "$name" "$target")'"
done
# The same controller, whatever the arithmetic the test file asked for.
controller() { field controller "$1" | sed 's/ (Q31 controller and filter)$//'; }
[ "$(controller "$host")" = "$(controller "$target")" ] || fail "controller differs: '$(controller "$host")' vs '$(controller "$target")'"
[ -n "$(field ticks "$target")" ] || fail "no summary in $target"
check() {  # check NAME TOLERANCE
  awk -v name="$1" -v tolerance="$2" -v arithmetic="$arithmetic" -v d="$(field "$1" "$host")" -v f="$(field "$1" "$target")" 'BEGIN {
    if (d == "" || f == "") { printf "FAIL: %s missing\n", name; exit 1 }
    difference = f - d; if (difference < 0) difference = -difference
    scale = d < 0 ? -d : d
    relative = scale > 0 ? difference / scale : difference
    printf "%-28s double %-12s %s %-12s relative difference %.2e (tolerance %.0e)\n", name, d, arithmetic, f, relative, tolerance
    exit relative <= tolerance ? 0 : 1 }' || fail "$1 outside its tolerance"
}
check "peak desired displacement" "$peaks_tolerance"
check "peak measured displacement" "$peaks_tolerance"
check "peak measured force" "$peaks_tolerance"
check "peak command" "$peaks_tolerance"
check "rms tracking error" "$rms_tolerance"
check "peak tracking error" "$peak_tracking_tolerance"
if [ "$(field "history checksum" "$host")" = "$(field "history checksum" "$target")" ]; then
  fail "the $arithmetic image's history equals the double one bit for bit: is it really a $arithmetic build?"
fi
exit $failed
