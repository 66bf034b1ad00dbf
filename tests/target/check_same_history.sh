#!/bin/sh
# Two images ran the same test to the same history: their summaries (every line but the
# image's own "target:" lines) are equal, history checksum included.
#   check_same_history.sh A/target.txt B/target.txt
set -eu
a=$(grep -v '^target: ' "$1")
b=$(grep -v '^target: ' "$2")
echo "$a" | grep -q '^history checksum: ' || { echo "check_same_history: no summary in $1" >&2; exit 1; }
if [ "$a" = "$b" ]; then
  echo "same summary and history: $(echo "$a" | grep '^history checksum: ')"
else
  echo "check_same_history: the summaries differ" >&2
  diff "$1" "$2" | grep -v 'target: ' >&2 || true
  exit 1
fi
