#!/bin/sh
# rtrace-ambset.sh — remakes rtrace-counts-ambset.tsv: the counting
# rtrace's walks with the ambient include/exclude options, on fixture
# cmds' sensor grid (test/data/rtrace/cmds.pts: 1 200 points at table
# height facing up) with -I -ab 2 -ad 512 -as 128.  The points themselves
# are no surface, so the lists decide only where the first bounce's
# samples land: "base" without a list, then -ae wall, -ai floor and
# -ai black (little of it in sight: about the first bounce alone).
# rtrace's default -u+ draws its samples at random, so a second run gives
# counts a few per cent apart (base 481 327 against the table's 475 627).
#
# Usage: RADCBIN=.../radc/build/bin RADLIB=.../rad/build/lib \
#        test/ref/rtrace-ambset.sh [fixtures] > test/data/ref/rtrace-counts-ambset.tsv
# Run from the top of the worktree.  Made with Radiance commit bcffc2b52d99.
set -e
: "${RADCBIN:?set RADCBIN to the counting build bin directory}"
: "${RADLIB:?set RADLIB to Radiance lib directory}"
FX=$(cd "${1:-../shared/fixtures}" && pwd)
PTS=$(pwd)/test/data/rtrace
RAYPATH=.:$RADLIB
export RAYPATH
printf 'case\tscene\toptions\tinput\tcalls\tcells\tfullcells\ttests\tprimary\tshadow\tambient\tspecular\ttrans\tother\n'
row() {     # name scene input options...
    name=$1 scene=$2 input=$3
    shift 3
    out=$(cd "$FX/scenes" && nice -n 19 "$RADCBIN/rtrace" -h "$@" "../octrees/$scene.oct" \
          < "$PTS/$scene.$input" 2>&1 >/dev/null)
    c=$(echo "$out" | sed -n 's/^RCOUNT calls= \([0-9]*\) cells= \([0-9]*\) fullcells= \([0-9]*\) tests= \([0-9]*\).*/\1\t\2\t\3\t\4/p')
    k=$(echo "$out" | sed -n 's/^RCOUNT_KIND primary= \([0-9]*\) shadow= \([0-9]*\) ambient= \([0-9]*\) specular= \([0-9]*\) trans= \([0-9]*\) other= \([0-9]*\).*/\1\t\2\t\3\t\4\t\5\t\6/p')
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$scene" "$*" "$input" "$c" "$k"
}
G="-I -ab 2 -ad 512 -as 128"
# shellcheck disable=SC2086
{
row base cmds pts $G
row ae-wall cmds pts $G -ae wall
row ai-floor cmds pts $G -ai floor
row ai-black cmds pts $G -ai black
}
