#!/bin/sh
# long.sh fuzzer SECONDS [EXECUTIONS] — fuzz one target for SECONDS in
# total (or until EXECUTIONS, summed over runs, are done), starting again
# after each crash/leak/timeout (the input is kept in build-fuzz/artifacts/),
# and print the executions summed over all runs and the CPU time used.
root=$(cd "$(dirname "$0")/../.." && pwd)
f=$1; total=$2; want=${3:-0}
name=$(basename "$f" | sed 's/^fz_//')
art=$root/build-fuzz/artifacts; corpus=$root/build-fuzz/corpus/$name
mkdir -p "$art" "$corpus"
cp -n "$root/test/fuzz/seeds/$name"/* "$corpus"/ 2>/dev/null
start=$(date +%s); runs=0; execs=0; fails=0
while :; do
    left=$((total - ($(date +%s) - start)))
    [ "$left" -gt 5 ] || break
    [ "$want" -eq 0 ] || [ "$execs" -lt "$want" ] || break
    cap=""; [ "$want" -eq 0 ] || cap="-runs=$((want - execs))"
    runs=$((runs + 1))
    "$f" $cap -max_total_time="$left" -timeout=${FUZZ_TIMEOUT:-60} -rss_limit_mb=2048 -max_len=65536 \
        -artifact_prefix="$art/$name-" -print_final_stats=1 "$corpus" \
        >"$art/$name.long.$runs.log" 2>&1 || fails=$((fails + 1))
    n=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$art/$name.long.$runs.log" | awk '{print $2}')
    execs=$((execs + ${n:-0}))
done
times > "$art/$name.times"     # not in a pipe: a subshell has no children
cpu=$(tail -1 "$art/$name.times" | awk '{print $1 " user, " $2 " system"}')
echo "$name: $execs executions in $(( $(date +%s) - start )) s ($cpu CPU), $runs runs, $fails stopped on a finding"
