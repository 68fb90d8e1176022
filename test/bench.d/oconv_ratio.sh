#!/bin/sh
# oconv_ratio.sh — CPU time of `raycost oconv -f` against Radiance's own
# oconv on office, terrain and balls, when RADBIN names the directory of a
# Radiance build (make bench RADBIN=...).  Each figure is the least CPU
# time (user+system) of 5 batches of 10 runs, the two programs' batches
# interleaved so that a busy machine slows both alike; ratio = ours/oconv.
# Part of `make bench` (test/bench.sh sets RAYCOST, ROOT, SHARED).
SCENES=$SHARED/scenes
if [ -z "$RADBIN" ] || [ ! -x "$RADBIN/oconv" ]; then
    echo "oconv ratio: set RADBIN to a Radiance bin directory to compare with oconv"
    exit 0
fi
[ -x /usr/bin/time ] || { echo "oconv ratio: /usr/bin/time missing, skipped"; exit 0; }
TMP=${TMPDIR:-/tmp}/raycost-bench-ratio.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT

# CPU seconds of 10 runs of "$@" on scene $1 (in $SCENES)
batch() {
    scene=$1; shift
    (cd "$SCENES" && /usr/bin/time -f '%U %S' -o "$TMP/t" sh -c \
        'for i in 1 2 3 4 5 6 7 8 9 10; do "$@" -f "$0" > /dev/null 2>&1 || exit 1; done' \
        "$scene.rad" "$@") || return 1
    awk '{ print $1 + $2 }' "$TMP/t"
}

min() { echo "if ($1 < $2) $1 else $2" | bc; }

printf '%-10s %10s %10s %7s\n' scene oconv_s raycost_s ratio
for name in office terrain balls; do
    [ -f "$SCENES/$name.rad" ] || continue
    a=999999; b=999999
    for run in 1 2 3 4 5; do
        x=$(batch "$name" "$RADBIN/oconv") || { echo "$name: oconv failed"; continue 2; }
        y=$(batch "$name" "$RAYCOST" oconv) || { echo "$name: raycost oconv failed"; continue 2; }
        a=$(min "$x" "$a"); b=$(min "$y" "$b")
    done
    printf '%-10s %10.3f %10.3f %7.2f\n' "$name" "$(echo "$a / 10" | bc -l)" \
        "$(echo "$b / 10" | bc -l)" "$(echo "$b / $a" | bc -l)"
done
