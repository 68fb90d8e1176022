#!/bin/sh
# rays.sh — `raycost rays` speed on the fixture octrees: rays/s and cells/s,
# one thread and all cores.  The rays are the reference ray files (random
# and view rays, 4,000-4,800 each), repeated to make the run measurable.
# Part of `make bench` (test/bench.sh sets RAYCOST, ROOT, SHARED).
RAYS=$SHARED/rays
OCTS=$SHARED/octrees
SCENES=$SHARED/scenes
TMP=${TMPDIR:-/tmp}/raycost-bench-rays.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT
NCPU=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)
REPEAT=${BENCH_RAY_REPEAT:-10}
printf '%-10s %7s %8s %12s %14s\n' scene threads rays rays/s cells/s
for name in prims chair cmds inst balls office terrain; do
    oct=$OCTS/$name.oct
    [ -f "$oct" ] || continue
    in=$TMP/$name.in
    : > "$in"
    for kind in random view; do
        [ -f "$RAYS/$name.$kind.ref" ] || continue
        tail -n +2 "$RAYS/$name.$kind.ref" | cut -d' ' -f1-6 >> "$TMP/$name.once"
    done
    [ -s "$TMP/$name.once" ] || continue
    i=0
    while [ $i -lt "$REPEAT" ]; do cat "$TMP/$name.once" >> "$in"; i=$((i + 1)); done
    for t in 1 "$NCPU"; do
        # the summary line: "... N rays, C cells/ray, ..., R rays/s ..."
        sum=$(cd "$SCENES" && "$RAYCOST" rays -t "$t" "$oct" < "$in" 2>&1 >/dev/null | tail -n 1)
        case $sum in *rays/s*) ;; *) echo "$name: $sum"; continue ;; esac
        echo "$sum" | awk -v n="$name" -v t="$t" '{
            for (i = 1; i <= NF; i++) {
                if ($(i+1) == "rays,") rays = $i
                if ($(i+1) == "cells/ray," && $i != "full") cpr = $i
                if ($(i+1) == "rays/s") rps = $i
            }
            printf "%-10s %7s %8s %12.0f %14.0f\n", n, t, rays, rps, rps * cpr
        }'
        [ "$t" = "$NCPU" ] && break
    done
done
echo "(compare: rtrace -h -oL on the same octree and rays, if Radiance is at hand)"
