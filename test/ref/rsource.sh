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
POINTS="0,0 0.3,0.2 1,-1 -0.7,0.4 2,1 0.1,-0.35 -1.5,-2 3,0.5"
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
