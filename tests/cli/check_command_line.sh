#!/bin/sh
# check_command_line.sh RTHS STATUS TEXT ARGS...: runs `RTHS ARGS...` and checks that it exits
# with STATUS and that its output (stdout and stderr) contains TEXT. For usage errors (status 2)
# it also checks that nothing went to stdout: a refused command line prints only the complaint.
rths=$1 status=$2 text=$3
shift 3
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$rths" "$@" >"$out" 2>"$err"
rc=$?
if [ "$rc" != "$status" ]; then
  echo "rths $*: exit status $rc, expected $status"
  cat "$out" "$err"
  exit 1
fi
if ! cat "$out" "$err" | grep -qF -- "$text"; then
  echo "rths $*: the output does not contain '$text'"
  cat "$out" "$err"
  exit 1
fi
if [ "$status" = 2 ] && [ -s "$out" ]; then
  echo "rths $*: a usage error printed to stdout:"
  cat "$out"
  exit 1
fi
echo "rths $*: exit $rc, says '$text'"
