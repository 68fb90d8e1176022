#!/bin/sh
# ambient.sh -- remakes test/ref/ambient.txt: the ambient rays (and leak
# tests) a counting rtrace traces for floor points of a closed room, the
# reference for test/t_ambient.c (ambient_room_reference).
#
#   RADBIN=.../rad/build/bin RADCBIN=.../radc/build/bin RADLIB=.../rad/build/lib \
#       sh test/ref/ambient.sh > test/ref/ambient.txt
#
# RADBIN: stock Radiance (oconv, getinfo); RADCBIN: the counting build's
# rtrace (../shared/tools/build-radiance.sh makes both); RADLIB: Radiance's
# lib folder, for RAYPATH; RADCOMMIT: the Radiance commit built, for the
# table's header.  Takes about a minute.
#
# The room: 6 x 5 x 3, grey plastic floor and walls, a glowing ceiling
# (radiance 1, no light source), a 1 x 1 x 1 grey block at (2..3, 2..3).
# At -ab 1 a hemisphere sample sees 1 on the ceiling and 0 elsewhere.
# Each setting runs RUNS times with -u+ (random seeds, a second apart),
# then once with -u-.
set -e
: "${RADBIN:?set RADBIN to Radiance's bin folder}"
: "${RADCBIN:?set RADCBIN to the counting build's bin folder}"
: "${RADLIB:?set RADLIB to Radiance's lib folder}"
RUNS=${RUNS:-4}
# AMBOUT: where to put the ambient file of the -af experiment (the table
# gives its counts either way); test/ref/ambient.amb is the one committed.
case ${AMBOUT:-} in ""|/*) ;; *) AMBOUT=$(pwd)/$AMBOUT ;; esac
RAYPATH=.:$RADLIB
export RAYPATH
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"

poly() {        # name material x0 y0 z0 ... (four vertices)
    printf '%s polygon %s\n0\n0\n12 %s\n\n' "$2" "$1" "$3"
}
{
    printf 'void plastic grey\n0\n0\n5 .5 .5 .5 0 0\n\n'
    printf 'void glow skyglow\n0\n0\n4 1 1 1 0\n\n'
    poly floor grey     '0 0 0  6 0 0  6 5 0  0 5 0'
    poly ceiling skyglow '0 0 3  0 5 3  6 5 3  6 0 3'
    poly wall_s grey    '0 0 0  0 0 3  6 0 3  6 0 0'
    poly wall_n grey    '0 5 0  6 5 0  6 5 3  0 5 3'
    poly wall_w grey    '0 0 0  0 5 0  0 5 3  0 0 3'
    poly wall_e grey    '6 0 0  6 0 3  6 5 3  6 5 0'
    poly block_top grey '2 2 1  3 2 1  3 3 1  2 3 1'
    poly block_s grey   '2 2 0  3 2 0  3 2 1  2 2 1'
    poly block_n grey   '2 3 0  2 3 1  3 3 1  3 3 0'
    poly block_w grey   '2 2 0  2 2 1  2 3 1  2 3 0'
    poly block_e grey   '3 2 0  3 3 0  3 3 1  3 2 1'
} > room.rad
"$RADBIN/oconv" room.rad > room.oct

# grid: 30 x 25 points 0.2 apart over the whole floor (and the block top);
# near: 30 x 12 points 0.1 apart along the block's south side.
awk 'BEGIN { for (j = 0; j < 25; j++) for (i = 0; i < 30; i++)
             printf "%.2f %.2f 1.5 0 0 -1\n", 0.1 + 0.2*i, 0.1 + 0.2*j }' > grid.txt
awk 'BEGIN { for (j = 0; j < 12; j++) for (i = 0; i < 30; i++)
             printf "%.2f %.2f 1.5 0 0 -1\n", 1.05 + 0.1*i, 1.05 + 0.1*j }' > near.txt

echo "# ambient rays and leak tests of a counting rtrace, made by test/ref/ambient.sh"
echo "# Radiance: $("$RADCBIN/rtrace" -version 2>&1 | head -1), commit ${RADCOMMIT:-unknown}"
echo "# cube: $("$RADBIN/getinfo" -d room.oct | cut -d: -f2)"
echo "# command: rtrace -h -ov -ab B -aa A -ar R -ad D -as S [-u-] room.oct < SET.txt"
echo "# set ab aa ar ad as | ambient rays of $RUNS -u+ runs, then -u- | leak tests (shadow rays), same runs"
head -30 near.txt > near30.txt
run() {         # set ab aa ar ad as
    amb=""; shd=""
    for k in $(seq 1 $RUNS) u; do
        u=""; [ "$k" = u ] && u="-u-"
        out=$("$RADCBIN/rtrace" $u -h -ov -ab $2 -aa $3 -ar $4 -ad $5 -as $6 room.oct \
              < $1.txt 2>&1 >/dev/null | grep RCOUNT_KIND)
        amb="$amb $(echo "$out" | sed 's/.*ambient= \([0-9]*\).*/\1/')"
        shd="$shd $(echo "$out" | sed 's/.*shadow= \([0-9]*\).*/\1/')"
        [ "$k" = u ] || sleep 1
    done
    echo "$* |$amb |$shd"
}
for set in grid near; do
    for s in ".1 256 1024 512" ".2 64 512 128" ".2 16 256 0" ".1 64 128 0" ".3 128 256 64"; do
        run $set 1 $s
    done
done
# two bounces: the walls' own records at level 1 (weight .5)
for s in ".2 16 256 0" ".2 64 512 128" ".1 64 128 0"; do
    run near30 2 $s
done

# -af: the first 30 near points twice with one ambient file (-u-, so
# the file is reproducible); the second run should reuse every record.
af() {
    "$RADCBIN/rtrace" -u- -h -ov -ab 1 -aa .2 -ar 16 -ad 256 -as 0 -af near30.amb room.oct \
        < near30.txt 2>&1 >/dev/null | grep RCOUNT_KIND | sed 's/.*ambient= \([0-9]*\).*/\1/'
}
first=$(af); second=$(af)
size=$(wc -c < near30.amb)
echo "# ambfile: first 30 near points, -u- -aa .2 -ar 16 -ad 256 -as 0 -af near30.amb"
echo "ambfile | $first | $second | $size"
[ -z "${AMBOUT:-}" ] || cp near30.amb "$AMBOUT"
