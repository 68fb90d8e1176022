#!/bin/sh
# run.sh SECONDS fuzzer... — run each fuzz target for SECONDS on its seed
# corpus (test/fuzz/corpus/<name>, seeded from the fixtures) plus the
# regression inputs in test/fuzz/regress/<name>; fail on any crash.
set -e
secs=$1; shift
root=$(cd "$(dirname "$0")/../.." && pwd)
for f in "$@"; do
    name=$(basename "$f" | sed 's/^fz_//')
    corpus=$root/build-fuzz/corpus/$name
    mkdir -p "$corpus"
    seeds=$root/test/fuzz/seeds/$name
    [ -d "$seeds" ] && cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
    regress=$root/test/fuzz/regress/$name
    if [ -d "$regress" ] && [ -n "$(ls "$regress")" ]; then
        "$f" -runs=1 "$regress"/*
    fi
    echo "== fuzz $name for ${secs}s"
    "$f" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 "$corpus" 2>&1 | grep -E 'stat::number_of_executed_units|ERROR|SUMMARY|Done' || true
    ls "$root"/crash-* "$root"/leak-* "$root"/timeout-* 2>/dev/null && exit 1
done
exit 0
