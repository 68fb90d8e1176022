#!/bin/sh
# octree.sh — `raycost oconv` speed and memory on the fixture scenes:
# objects, leaves, build seconds, objects/s, peak resident memory.
# Part of `make bench` (test/bench.sh sets RAYCOST, ROOT, SHARED).
SCENES=$SHARED/scenes
TMP=${TMPDIR:-/tmp}/raycost-bench-oct.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT
[ -x /usr/bin/time ] || { echo "octree: /usr/bin/time missing, skipped"; exit 0; }
# seconds = wall clock; cpu = user+system (what counts on a busy machine);
# objects/s per cpu second.
printf '%-14s %8s %9s %8s %7s %10s %9s %9s\n' scene objects leaves seconds cpu objects/s peakMB outMB
for spec in prims: chair: cmds: inst: balls: office: terrain: \
            "office:-n 2" "terrain:-n 2" "inst:-n 2" "balls:-n 2"; do
    name=${spec%%:*}
    opts=${spec#*:}
    [ -f "$SCENES/$name.rad" ] || continue
    out=$TMP/$name.oct
    # best of 3 wall-clock runs (the machine may be busy)
    best=""; bestcpu=""
    for run in 1 2 3; do
        (cd "$SCENES" && /usr/bin/time -f '%e %U %S %M' -o "$TMP/time" \
            "$RAYCOST" oconv -w -f $opts "$name.rad" > "$out") || { echo "$name: oconv failed"; continue 2; }
        set -- $(cat "$TMP/time")
        cpu=$(echo "$2 + $3" | bc)
        if [ -z "$best" ] || [ "$(echo "$cpu < $bestcpu" | bc)" = 1 ]; then
            best=$1; bestcpu=$cpu; mem=$4
        fi
    done
    set -- $("$RAYCOST" getinfo -s "$out")
    objs=$3; leaves=$5
    rate=$(echo "if ($bestcpu > 0) $objs / $bestcpu else 0" | bc)
    [ "$rate" = 0 ] && rate="-"           # too fast to time
    size=$(wc -c < "$out")
    label="$name${opts:+ $opts}"
    printf '%-14s %8s %9s %8s %7.2f %10s %9.1f %9.1f\n' "$label" "$objs" "$leaves" "$best" \
        "$bestcpu" "$rate" \
        "$(echo "$mem / 1024" | bc -l)" "$(echo "$size / 1048576" | bc -l)"
done
