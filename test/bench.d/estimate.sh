#!/bin/sh
# estimate.sh — `raycost estimate` speed: the seconds of the estimate
# itself (after reading or building the tree) on the fixture octrees and
# on a synthetic 1,000,000-object scene (goal: under 2 s).  Wall and CPU
# seconds are both shown, since a busy machine inflates the wall figure.
# Part of `make bench` (test/bench.sh sets RAYCOST, ROOT, SHARED).
TMP=${TMPDIR:-/tmp}/raycost-bench-est.$$
mkdir -p "$TMP" || exit 0
trap 'rm -rf "$TMP"' EXIT

num() {     # the number under a JSON key of our one-key-per-line output
    sed -n "s/^  \"$1\": \([-0-9.e+]*\),*$/\1/p" "$2" | head -1
}

printf '%-24s %9s %9s %8s %8s %8s %8s\n' input objects leaves Ct read_s est_s est_cpu
row() {     # label, then the arguments of raycost estimate (run in $dir)
    label=$1; shift
    (cd "$dir" && "$RAYCOST" estimate -w --json "$@") > "$TMP/out.json" 2>"$TMP/err" \
        || { echo "$label: estimate failed: $(head -1 "$TMP/err")"; return; }
    f=$TMP/out.json
    printf '%-24s %9s %9s %8.4f %8.3f %8.3f %8.3f\n' "$label" "$(num objects $f)" \
        "$(num leaves $f)" "$(num Ct $f)" "$(num read_seconds $f)" "$(num seconds $f)" \
        "$(num cpu_seconds $f)"
}

dir=$SHARED/scenes
for oct in office office.n4 terrain balls inst; do
    [ -f "$SHARED/octrees/$oct.oct" ] && row "$oct.oct" "$SHARED/octrees/$oct.oct"
done

# 1M objects: half small spheres, half small triangles, uniform in a
# 100-unit cube (awk's rand with a fixed seed: the same scene every run).
awk 'BEGIN { srand(7); print "void plastic m 0 0 5 .5 .5 .5 0 0"
  for (i = 0; i < 1000000; i++) { x = rand()*100; y = rand()*100; z = rand()*100
    if (i % 2) printf "m sphere s%d 0 0 4 %.4f %.4f %.4f %.4f\n", i, x, y, z, 0.05 + rand()*0.2
    else printf "m polygon p%d 0 0 9 %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", i, \
        x, y, z, x + 0.3, y, z + 0.1, x, y + 0.3, z } }' > "$TMP/big.rad"
dir=$TMP
row "synthetic 1M" big.rad
row "synthetic 1M box only" --no-surface big.rad
