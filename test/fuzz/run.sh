#!/bin/sh
# run.sh SECONDS fuzzer... — for each fuzz target: replay its regression
# inputs (test/fuzz/regress/<name>, must all pass), then fuzz it for
# SECONDS from its corpus (build-fuzz/corpus/<name>, seeded from
# test/fuzz/seeds/<name>).  Any crash, leak or timeout fails the run; the
# input that caused it is left in build-fuzz/artifacts/.
set -e
secs=$1; shift
root=$(cd "$(dirname "$0")/../.." && pwd)
art=$root/build-fuzz/artifacts
mkdir -p "$art"
status=0
for f in "$@"; do
    name=$(basename "$f" | sed 's/^fz_//')
    corpus=$root/build-fuzz/corpus/$name
    mkdir -p "$corpus"
    seeds=$root/test/fuzz/seeds/$name
    [ -d "$seeds" ] && cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
    regress=$root/test/fuzz/regress/$name
    if [ -d "$regress" ] && [ -n "$(ls "$regress")" ]; then
        echo "== $name: $(ls "$regress" | wc -l) regression inputs"
        "$f" -runs=1 -timeout=30 -rss_limit_mb=2048 "$regress"/* >"$art/$name.regress.log" 2>&1 \
            || { echo "FAIL: $name regression (see $art/$name.regress.log)"; status=1; continue; }
    fi
    [ "$secs" -gt 0 ] || continue
    echo "== fuzz $name for ${secs}s"
    if ! "$f" -max_total_time="$secs" -timeout=30 -rss_limit_mb=2048 -max_len=65536 \
            -artifact_prefix="$art/$name-" -print_final_stats=1 "$corpus" \
            >"$art/$name.log" 2>&1; then
        echo "FAIL: $name (see $art/$name.log)"
        grep -E 'ERROR|SUMMARY|Test unit written' "$art/$name.log" | head -5
        status=1
    fi
    grep -E 'stat::number_of_executed_units|Done [0-9]+ runs' "$art/$name.log" | tail -2
done
exit $status
