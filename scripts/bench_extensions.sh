#!/usr/bin/env bash
# Whether the protocol extensions (docs/protocol.md section 5: the pipelined step) pay: alternating
# pairs of the same run of cases/flexible.textproto with them (the default) and without
# (--basic-protocol), the mean step_seconds of each phase (history.csv) without its first 10 steps;
# prints the medians, the ranges and the pairwise ratios basic / extensions.
#
#   scripts/bench_extensions.sh [--pairs N] [--steps S] [--out DIR]
#
# Defaults: 5 pairs of 300 held + 300 coupled steps, runs kept in a temporary folder (removed at
# the end unless --out is given). Needs a built build/ (deploy/build.sh) and a quiet machine.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "scripts/bench_extensions.sh [--pairs N] [--steps S] [--out DIR]" "$@"
pairs=5 steps=300 out=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --pairs) pairs=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) cli_unknown scripts/bench_extensions.sh "$1" ;;
  esac
done
[[ $pairs =~ ^[1-9][0-9]*$ ]] || { echo "scripts/bench_extensions.sh: --pairs '$pairs' is not a whole number >= 1" >&2; exit 2; }
[[ $steps =~ ^[1-9][0-9]*$ && $steps -gt 10 ]] || { echo "scripts/bench_extensions.sh: --steps '$steps' is not a whole number > 10" >&2; exit 2; }
keep=1
if [[ -z $out ]]; then out=$(mktemp -d); keep=0; fi
mkdir -p "$out"
cd "$root"
for ((i = 1; i <= pairs; ++i)); do
  for mode in ext basic; do
    extra=()
    [[ $mode == basic ]] && extra=(--basic-protocol)
    bash deploy/launch.sh cases/flexible.textproto --quiet --no-plots --overwrite \
      --set hold.max_steps="$steps" --max-steps "$steps" "${extra[@]}" --out "$out/$mode$i" >/dev/null
  done
done
/usr/bin/python3 - "$out" "$pairs" <<'PY'
import csv, statistics as st, sys
out, pairs = sys.argv[1], int(sys.argv[2])
def means(mode, phase):
    xs = []
    for i in range(1, pairs + 1):
        rows = [r for r in csv.DictReader(open(f"{out}/{mode}{i}/history.csv")) if r["phase"] == phase]
        xs.append(st.mean(float(r["step_seconds"]) for r in rows[10:]) * 1e3)
    return xs
for phase in ("held", "coupled"):
    e, b = means("ext", phase), means("basic", phase)
    print(f"{phase:8s} extensions {st.median(e):.3f} ms ({min(e):.3f}-{max(e):.3f}), "
          f"basic {st.median(b):.3f} ms ({min(b):.3f}-{max(b):.3f}); basic / extensions: "
          f"medians {st.median(b) / st.median(e):.3f}, pairs {' '.join(f'{y / x:.3f}' for x, y in zip(e, b))}")
PY
[[ $keep == 1 ]] || rm -rf "$out"
