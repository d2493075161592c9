#!/usr/bin/env bash
# A stopped (SIGSTOP) coordinator: the services' idle deadline (set by the launcher; 2 s here)
# fires and each says why it exits. Once continued, the coordinator names the service that is
# gone and the launcher ends with status 3.
source "$(dirname "$0")/lib.sh"
out=$work/run
launch_bg "${plate[@]}" --set end_time=400 --set output.interval=0 --service-idle-timeout 2 --out "$out"
wait_for 60 test -s "$out/history.csv" || fail "the run did not start within 60 s"
record
coordinator=""
for e in "${started[@]}"; do
  p=${e%%:*}
  ours "$e" && [[ $(tr '\0' ' ' </proc/"$p"/cmdline 2>/dev/null) == *bin/coordinator\ * ]] && coordinator=$p
done
[[ -n $coordinator ]] || fail "no coordinator among the launcher's processes"
kill -STOP "$coordinator"
wait_for 20 grep -q "no request for 2 s" "$out/fluid.log" || fail "the fluid service did not time out"
wait_for 20 grep -q "no request for 2 s" "$out/structure.log" || fail "the structure service did not time out"
expect_in "$out/fluid.log" "the coordinator is stopped, hung or gone"
kill -CONT "$coordinator"
launcher_status 60
[[ $status -eq 3 ]] || fail "the launcher's status is $status, not 3"
expect_in "$out/coordinator.log" "fluid"
none_left 5
pass "a stopped coordinator: both services exit after their idle deadline, saying so; status 3 after"
