#!/usr/bin/env bash
# Runs every libFuzzer harness (fuzz/) and the Python structure solver's fuzz loop for SECONDS in
# all, seeded with the recorded runs in fuzz/seeds/, and prints one line per harness: inputs, CPU
# seconds (user + system), inputs per CPU-second, coverage, findings (docs/reliability.md,
# "Fuzzing").
#
#   scripts/fuzz.sh SECONDS [--only NAME] [--jobs N] [--runs N] [--no-build]
#
# Builds the harnesses first into build-fuzz/ (clang, -DTHINFSI_FUZZ=ON; THINFSI_DEPS=fuzz
# deploy/install-deps.sh installs clang). The corpus of each harness grows in
# build-fuzz/fuzz-work/corpus/NAME between runs; a finding (crash, hang over 10 s, leak, sanitizer
# report) is saved as build-fuzz/fuzz-work/NAME-crash-* and makes the exit status 1.
# --only NAME[,NAME...]: those harnesses (codec, recording, peer_reply, fluid_request,
# rod_request, rigid_request, fluid_session, rod_session, rigid_session, python). --jobs N:
# harnesses run N at a time (default 1), each its share of SECONDS * N. --runs N: each harness
# also stops after N inputs (the long run: scripts/fuzz.sh 86400 --runs 1000000 --jobs 2).
# The sanitizers' options are those of scripts/lib/fuzz_options.sh. Environment:
# THINFSI_FUZZ_BUILD_DIR (default build-fuzz/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "scripts/fuzz.sh SECONDS [--only NAME] [--jobs N] [--runs N] [--no-build]" "$@"
source "$root/scripts/lib/fuzz_options.sh"  # the sanitizers' options, seeds, per-input limits
die() { echo "fuzz.sh: $*" >&2; exit 2; }
[[ $# -ge 1 && $1 =~ ^[0-9]+$ && $1 -gt 0 ]] ||
  die "give the total run time in whole seconds > 0, e.g. scripts/fuzz.sh 60; got '${1:-}'"
seconds=$1; shift
only="" jobs=1 build_it=1 runs=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --only) only=${2:?--only needs a harness name}; shift 2 ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
    --runs) runs=${2:?--runs needs a number}; shift 2 ;;
    --no-build) build_it=""; shift ;;
    *) cli_unknown fuzz.sh "$1" ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "--jobs needs a whole number >= 1; got '$jobs'"
[[ $runs =~ ^[0-9]+$ ]] || die "--runs needs a whole number of inputs (0: no limit); got '$runs'"
build=${THINFSI_FUZZ_BUILD_DIR:-$root/build-fuzz}
all=("${fuzz_harnesses[@]}")
harnesses=("${all[@]}")
if [[ -n $only ]]; then
  IFS=, read -r -a harnesses <<<"$only"
  for name in "${harnesses[@]}"; do
    [[ " ${all[*]} " == *" $name "* ]] || die "--only $name: no such harness (${all[*]})"
  done
fi
if [[ -n $build_it ]]; then
  command -v clang++ >/dev/null ||
    die "clang++ is missing: THINFSI_DEPS=fuzz bash deploy/install-deps.sh installs it"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DTHINFSI_FUZZ=ON -DTHINFSI_BUILD_TESTS=OFF \
    -DTHINFSI_BUILD_BENCHMARKS=OFF ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} \
    >/dev/null
  cmake --build "$build" -j "$(nproc)" --target codec_fuzz recording_fuzz peer_reply_fuzz \
    fluid_request_fuzz rod_request_fuzz rigid_request_fuzz fluid_session_fuzz rod_session_fuzz rigid_session_fuzz fuzz_seeds thinfsi_coupling_python \
    >"$build/fuzz-build.log" 2>&1 || { tail -30 "$build/fuzz-build.log" >&2; exit 1; }
fi
work=$build/fuzz-work
mkdir -p "$work"
# Seed corpora from the recorded runs (fuzz/seeds/README.md).
seeds=$work/seeds
fuzz_make_seeds "$build" "$root" "$seeds"
share=$(( seconds * jobs / ${#harnesses[@]} ))
(( share >= 1 )) || share=1
run_one() {  # run_one NAME: the harness for $share seconds; its log in $work/NAME.log
  local name=$1 corpus=$work/corpus/$1
  mkdir -p "$corpus"
  local timed=(/usr/bin/time -f "%U %S" -o "$work/$name.time")
  if [[ $name == python ]]; then
    "${timed[@]}" /usr/bin/python3 "$root/fuzz/structure_solver_fuzz.py" "$share" "$root/fuzz/seeds/plate.rec" \
      "$root/fuzz/seeds/flexible_short.rec" --bindings "$build/python" --inputs "$runs" \
      >"$work/$name.log" 2>&1
    return
  fi
  # shellcheck disable=SC2046
  "${timed[@]}" "$build/bin/${name}_fuzz" "$corpus" $(fuzz_seed_dirs "$seeds" "$name") \
    -max_total_time="$share" -runs="$((runs > 0 ? runs : -1))" $(fuzz_limits "$name") \
    -print_final_stats=1 \
    -artifact_prefix="$work/$name-" >"$work/$name.log" 2>&1
}
stamp=$work/.started
touch "$stamp"
status=0
pids=() names=()
for name in "${harnesses[@]}"; do
  run_one "$name" & pids+=($!) names+=("$name")
  if (( ${#pids[@]} >= jobs )); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
printf "%-14s %10s %8s %8s %8s %8s  %s\n" harness inputs cpu_s in/cpu-s cov ft findings
for name in "${harnesses[@]}"; do
  log=$work/$name.log
  cpu=$(awk 'END { printf "%.0f", $1 + $2 }' "$work/$name.time" 2>/dev/null || true)
  if [[ $name == python ]]; then
    # "python fuzz: INPUTS RATE - - FINDINGS  (...)"
    line=$(sed -n 's/^python fuzz: //p' "$log" | tail -1)
    [[ -n $line ]] || { echo "python         failed:"; tail -5 "$log"; status=1; continue; }
    read -r runs _ _ _ found _ <<<"$line"
    printf "%-14s %10s %8s %8s %8s %8s  %s\n" python "$runs" "${cpu:-?}" \
      "$(( cpu > 0 ? runs / cpu : 0 ))" - - "$found"
    continue
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  # (a harness that stops at its first inputs prints no coverage: "?", and its finding below)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  # Findings of this run only (earlier ones stay in $work).
  found=$(find "$work" -maxdepth 1 -newer "$stamp" \( -name "$name-crash-*" -o -name "$name-leak-*" \
    -o -name "$name-timeout-*" -o -name "$name-oom-*" \) | wc -l)
  rate=$(( ${cpu:-0} > 0 ? ${runs:-0} / cpu : 0 ))
  printf "%-14s %10s %8s %8s %8s %8s  %s\n" "$name" "${runs:-?}" "${cpu:-?}" "$rate" \
    "${cov:-?}" "${ft:-?}" "$found"
  (( found == 0 )) ||
    { status=1; grep -v "libprotobuf" "$log" | grep -m3 -E "ERROR|SUMMARY|fuzz check failed" || true; }
done
exit $status
