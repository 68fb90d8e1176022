#!/bin/sh
# rsource.sh — remakes rsource.tsv: how many shadow rays the counting
# rtrace sends from one floor point to one lamp, per lamp shape, point and
# -ds, with nothing in the way: with -dt 0 that is the number of the
# lamp's partitions whose sample reaches it (spec rpict.md §4.2).
#
# With the argument "pretest" it makes rsource-pretest.tsv instead: the
# shadow rays of the virtual-source pretest (-dr 1) at each -dp for the
# mirror scenes, from one input ray that misses everything.
#
# With "jitter": rsource-jitter.tsv, the same counts at -ds .05 with
# -dj .5/.9/1 and random sampling (-u+), summed over 16 runs.
#
# Usage: RADBIN=.../rad/build/bin RADCBIN=.../radc/build/bin \
#        RADLIB=.../rad/build/lib test/ref/rsource.sh > test/ref/rsource.tsv
# RADBIN: stock Radiance (oconv); RADCBIN: the counting build's rtrace
# (../shared/tools/build-radiance.sh makes both); RADLIB: Radiance's lib.
# Made with Radiance commit bcffc2b52d99 (RADIANCE 6.1a).
set -e
: "${RADBIN:?set RADBIN to the stock Radiance bin directory}"
: "${RADCBIN:?set RADCBIN to the counting build bin directory}"
: "${RADLIB:?set RADLIB to Radiance lib directory}"
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
RAYPATH=.:$RADLIB
export RAYPATH
if [ "$1" = pretest ]; then
    printf 'scene\tdp\tshadow\n'
    for scene in mirror mirror-shade; do
        "$RADBIN/oconv" "$here/rsource/$scene.rad" > "$tmp/$scene.oct"
        for dp in 16 64 256 512 1024 4096; do
            n=$(echo "0 0 50 0 0 1" | "$RADCBIN/rtrace" -h -ov -ab 0 -dr 1 -dp "$dp" -u- \
                "$tmp/$scene.oct" 2>&1 >/dev/null |
                sed -n 's/.*RCOUNT_KIND.* shadow= *\([0-9]*\).*/\1/p')
            printf '%s\t%s\t%s\n' "$scene" "$dp" "$n"
        done
    done
    exit 0
fi
if [ "$1" = jitter ]; then
    printf 'shape\tdj\tx\ty\truns\tshadow\n'
    for shape in pent disk tri cyl ball; do
        "$RADBIN/oconv" "$here/rsource/$shape.rad" > "$tmp/$shape.oct"
        for p in 0,0 0.45,0.15 1,-1; do
            x=${p%,*}; y=${p#*,}
            for dj in .5 .9 1; do
                tot=0
                for run in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16; do
                    n=$(echo "$x $y 0.5 0 0 -1" | "$RADCBIN/rtrace" -h -ov -ab 0 -dt 0 -dr 0 \
                        -u+ -dj "$dj" -ds .05 "$tmp/$shape.oct" 2>&1 >/dev/null |
                        sed -n 's/.*RCOUNT_KIND.* shadow= *\([0-9]*\).*/\1/p')
                    tot=$((tot + n))
                done
                printf '%s\t%s\t%s\t%s\t16\t%s\n' "$shape" "$dj" "$x" "$y" "$tot"
            done
        done
    done
    exit 0
fi
POINTS="0,0 0.3,0.2 1,-1 -0.7,0.4 2,1 0.1,-0.35 -1.5,-2 3,0.5 0.45,0.15 0.29,-0.41 -0.05,0.52 0.6,0.02"
DSS=".5 .25 .1 .05 .02"
printf 'shape\tds\tx\ty\tshadow\n'
for shape in rect tri pent disk cyl ball square; do
    "$RADBIN/oconv" "$here/rsource/$shape.rad" > "$tmp/$shape.oct"
    for p in $POINTS; do
        x=${p%,*}; y=${p#*,}
        for ds in $DSS; do
            n=$(echo "$x $y 0.5 0 0 -1" | "$RADCBIN/rtrace" -h -ov -ab 0 -dt 0 -dr 0 -u- \
                -ds "$ds" "$tmp/$shape.oct" 2>&1 >/dev/null |
                sed -n 's/.*RCOUNT_KIND.* shadow= *\([0-9]*\).*/\1/p')
            printf '%s\t%s\t%s\t%s\t%s\n' "$shape" "$ds" "$x" "$y" "$n"
        done
    done
done
