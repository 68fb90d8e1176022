#!/bin/sh
# octree.sh — `raycost oconv` speed and memory on the fixture scenes:
# objects, leaves, build seconds, objects/s, peak resident memory.
# Part of `make bench` (test/bench.sh sets RAYCOST, ROOT, SHARED).
SCENES=$SHARED/scenes
TMP=${TMPDIR:-/tmp}/raycost-bench-oct.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT
[ -x /usr/bin/time ] || { echo "octree: /usr/bin/time missing, skipped"; exit 0; }
printf '%-14s %8s %9s %8s %10s %9s %9s\n' scene objects leaves seconds objects/s peakMB outMB
for spec in prims: chair: cmds: inst: balls: office: terrain: \
            "office:-n 2" "terrain:-n 2" "inst:-n 2" "balls:-n 2"; do
    name=${spec%%:*}
    opts=${spec#*:}
    [ -f "$SCENES/$name.rad" ] || continue
    out=$TMP/$name.oct
    # best of 3 wall-clock runs (the machine may be busy)
    best=""
    for run in 1 2 3; do
        (cd "$SCENES" && /usr/bin/time -f '%e %M' -o "$TMP/time" \
            "$RAYCOST" oconv -w -f $opts "$name.rad" > "$out") || { echo "$name: oconv failed"; continue 2; }
        set -- $(cat "$TMP/time")
        if [ -z "$best" ] || [ "$(echo "$1 < $best" | bc)" = 1 ]; then best=$1; mem=$2; fi
    done
    set -- $("$RAYCOST" getinfo -s "$out")
    objs=$3; leaves=$5
    rate=$(echo "if ($best > 0) $objs / $best else 0" | bc)
    size=$(wc -c < "$out")
    label="$name${opts:+ $opts}"
    printf '%-14s %8s %9s %8s %10s %9.1f %9.1f\n' "$label" "$objs" "$leaves" "$best" "$rate" \
        "$(echo "$mem / 1024" | bc -l)" "$(echo "$size / 1048576" | bc -l)"
done
