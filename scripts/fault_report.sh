#!/usr/bin/env bash
# Runs the fault-injection suite (tests/faults) against a build and prints a Markdown table: each
# fault, its result (PASS, FAIL or SKIP with the reason) and what the test saw. The table of
# docs/reliability.md is this one with the user's view beside it.
#
#   scripts/fault_report.sh [BUILD_DIR]     (default build/; build it first: bash deploy/build.sh)
#
# The disk-full test mounts a tmpfs and is skipped unless run as root.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
[[ -x $build/bin/coordinator ]] || { echo "fault_report: no $build/bin/coordinator; build first" >&2; exit 2; }
export THINFSI_ROOT=$root THINFSI_BUILD=$build
failed=0
echo "| fault test | result | seconds | what it checked, or why it failed |"
echo "|---|---|---|---|"
if [[ -x $build/bin/model_faults_tests ]]; then
  start=$SECONDS
  if log=$("$build/bin/model_faults_tests" 2>&1); then
    echo "| model_faults_tests (in one process) | PASS | $((SECONDS - start)) | $(grep -c '^\[       OK \]' <<<"$log") refused requests and damaged files |"
  else
    failed=1
    echo "| model_faults_tests (in one process) | FAIL | $((SECONDS - start)) | $(grep '^\[  FAILED  \]' <<<"$log" | head -3 | tr '\n' ' ') |"
  fi
fi
for script in "$root"/tests/faults/*.sh; do
  name=$(basename "$script" .sh)
  [[ $name == lib ]] && continue
  start=$SECONDS
  log=$(bash "$script" 2>&1)
  status=$?
  case $status in
    0) result=PASS; line=$(grep '^PASS: ' <<<"$log" | tail -1) ;;
    77) result=SKIP; line=$(grep '^SKIP: ' <<<"$log" | tail -1) ;;
    *) result=FAIL; failed=1; line=$(grep -m1 '^FAIL: ' <<<"$log" || tail -1 <<<"$log") ;;
  esac
  line=${line#*: }
  echo "| $name | $result | $((SECONDS - start)) | ${line//|/\\|} |"
done
echo
echo "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1), $(uname -sr), $(date -u +%Y-%m-%dT%H:%MZ)"
exit $failed
