#!/bin/sh
# trace.sh — `raycost trace` render speed on the five built-in models
# (scale 1, octree -n 6, each model's own view): CPU microseconds per ray
# at -ab 0 and -ab 1, one thread, best of three (trace's CPU figure is the
# render's, without the octree load).  Part of `make bench`.
TMP=${TMPDIR:-/tmp}/raycost-bench-trace.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT
# "... 0.43 s wall, 0.41 s cpu, ..." and the "all  RAYS ..." table row
cpu_rays() {
    "$RAYCOST" trace -t 1 -x "$1" -y "$1" -ab "$2" -ad 16 -o "$TMP/x.hdr" --no-predict \
        $view "$3" 2>&1 | awk '/ s cpu/ { for (i = 1; i < NF; i++) if ($(i+1) == "s" && $(i+2) == "cpu,") c = $i }
                          $1 == "all" { r = $2 } END { print c, r }'
}
best() {        # best of three: "cpu rays"
    b=""
    for k in 1 2 3; do
        one=$(cpu_rays "$1" "$2" "$3")
        b=$(echo "$one $b" | awk 'NF < 4 || $1 < $3 { print $1, $2; next } { print $3, $4 }')
    done
    echo "$b"
}
printf '%-11s %4s %6s %10s %10s\n' model ab res rays us/ray
for m in office conference crate balls teapot; do
    "$RAYCOST" model "$m" > "$TMP/$m.rad" 2>/dev/null && "$RAYCOST" oconv "$TMP/$m.rad" > "$TMP/$m.oct" || continue
    view=$("$RAYCOST" model "$m" --view)
    for ab in 0 1; do
        res=$([ "$ab" = 0 ] && echo 384 || echo 96)
        set -- $(best "$res" "$ab" "$TMP/$m.oct")
        echo "$m $ab $res $1 $2" |
            awk '{ printf "%-11s %4s %6s %10d %10.3f\n", $1, $2, $3, $5, 1e6 * $4 / $5 }'
    done
done
