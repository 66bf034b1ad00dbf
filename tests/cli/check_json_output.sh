#!/bin/sh
# check_json_output.sh KEY RTHS ARGS...: runs `RTHS ARGS...` (which has --json among ARGS) and
# checks that it exits 0 and that stdout is one JSON object holding KEY and the rths commit.
key=$1 rths=$2
shift 2
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$rths" "$@" >"$out" || { echo "rths $*: exit status $?"; cat "$out"; exit 1; }
python3 - "$out" "$key" <<'PY' || { cat "$out"; exit 1; }
import json, sys
document = json.load(open(sys.argv[1]))
for key in (sys.argv[2], "rths_commit"):
    if key not in document:
        sys.exit(f"stdout is JSON but has no {key!r}")
print(f"stdout is one JSON object with {sys.argv[2]!r} = {str(document[sys.argv[2]])[:60]} and rths_commit {document['rths_commit']}")
PY
