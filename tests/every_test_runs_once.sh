#!/usr/bin/env bash
# make test runs each test once (tests/CMakeLists.txt): a test labelled "plain" in the plain host
# build (test preset "plain"), any other under ASan + UBSan (preset "asan" excludes "plain").
# A "plain" test that the plain build does not know would run nowhere: this happens when its
# program is missing from rths_plain_suite, since GoogleTest's tests are only registered once
# their program is built. So: every "plain" test registered in the ASan build must be one the
# plain preset runs, and neither run may be empty.
# Usage: every_test_runs_once.sh HOST_BUILD_DIR ASAN_BUILD_DIR (from the source root)
set -euo pipefail
host_build=${1:?host build folder}
asan_build=${2:?asan build folder}
for folder in "$host_build" "$asan_build"; do
  if [ ! -f "$folder/CTestTestfile.cmake" ]; then
    echo "every_test_runs_once: $folder: no configured build (no CTestTestfile.cmake)" >&2
    exit 2
  fi
done
names() { sed -n 's/^ *Test *#[0-9]*: //p' | sort; }
plain_runs=$(ctest --preset plain -N | names)
asan_runs=$(ctest --preset asan -N | names)
plain_in_asan_build=$(ctest --test-dir "$asan_build" -N -L '^plain$' | names)
[ -n "$plain_runs" ] || { echo "every_test_runs_once: the plain preset runs no test" >&2; exit 1; }
[ -n "$asan_runs" ] || { echo "every_test_runs_once: the asan preset runs no test" >&2; exit 1; }
# What must not run under a sanitizer (QEMU, UML, benchmarks, the sweeps), by name or label: a
# test that has lost its "plain" label shows here.
wrong=$( (ctest --preset asan -N -L '^(target|bench|fuzz|slicot)$' | names
          echo "$asan_runs" | grep -E '^(can_uml|can_a53|NumericFieldSweep[.])' || true) | sort -u | sed '/^$/d')
if [ -n "$wrong" ]; then
  echo "every_test_runs_once: these tests need the plain build but are not labelled \"plain\":" >&2
  echo "$wrong" >&2
  exit 1
fi
missing=$(comm -23 <(echo "$plain_in_asan_build") <(echo "$plain_runs"))
if [ -n "$missing" ]; then
  echo "every_test_runs_once: these \"plain\" tests would run nowhere (add their program to rths_plain_suite):" >&2
  echo "$missing" >&2
  exit 1
fi
both=$(comm -12 <(echo "$plain_runs") <(echo "$asan_runs"))
if [ -n "$both" ]; then
  echo "every_test_runs_once: these tests would run in both builds:" >&2
  echo "$both" >&2
  exit 1
fi
echo "every_test_runs_once: $(echo "$plain_runs" | wc -l) tests in the plain build, $(echo "$asan_runs" | wc -l) under ASan + UBSan"
