#!/bin/sh
# The sealed image's header names the rths version and commit it was built from, the same as
# the host tools' `rths --version` (both come from build_identity.cmake at configure time).
#   check_image_identity.sh RTHS IMAGE.bin
set -u
rths=$1 image=$2
line=$("$rths" --version) || { echo "FAIL: $rths --version"; exit 1; }
expected_version=$(echo "$line" | sed -n 's/^rths \([^ ]*\) (commit .*)$/\1/p')
expected_commit=$(echo "$line" | sed -n 's/^rths [^ ]* (commit \(.*\))$/\1/p')
# The header at 0xC0: magic, version, size, length, CRC (16 bytes), rths_version[16], rths_commit[24].
field() { dd if="$image" bs=1 skip=$(($1)) count=$2 2>/dev/null | tr -d '\000'; }
version=$(field 0xC0+16 16)
commit=$(field 0xC0+32 24)
echo "host: rths $expected_version (commit $expected_commit); image header: rths $version (commit $commit)"
[ -n "$expected_commit" ] || { echo "FAIL: cannot read the commit from '$line'"; exit 1; }
[ "$version" = "$expected_version" ] || { echo "FAIL: the header's version is '$version'"; exit 1; }
[ "$commit" = "$expected_commit" ] || { echo "FAIL: the header's commit is '$commit'"; exit 1; }
echo "PASS"
