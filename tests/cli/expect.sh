#!/usr/bin/env bash
# expect.sh STATUS PATTERN COMMAND...: runs COMMAND and passes when it exits with STATUS and its
# output (stdout and stderr together) matches the extended regular expression PATTERN.
set -uo pipefail
want=$1 pattern=$2
shift 2
output=$("$@" 2>&1 </dev/null)
status=$?
printf '%s\n' "$output"
if [[ $status -ne $want ]]; then
  echo "expect.sh: '$*' exited $status, expected $want" >&2
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
  echo "expect.sh: the output of '$*' does not match '$pattern'" >&2
  exit 1
fi
