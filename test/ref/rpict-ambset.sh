#!/bin/sh
# rpict-ambset.sh — remakes rpict-counts-ambset.tsv: the counting rpict's
# walks with the ambient include/exclude options (-ai -ae -aI -aE), each
# case next to the same render without them (its "base" row), so that a
# test can tell that the options were obeyed.  Rows:
#
#   inst-*    fixture inst (chairs instanced from chair.oct), its view at
#             128x128 -ab 1: -ae wall; -ai fabric (the chairs' material,
#             inside the instanced octree: it includes nothing, see
#             inst-ae-fabric); -ae fabric, which excludes nothing, since
#             chair.oct's fabric repeats the main scene's definition and
#             rpict's list never hears of it; -ae wall -ai fabric (the
#             second kind starts the list again: -ai fabric alone); and
#             -ae wall -aE rpict-ambset-exclude.txt (a file of names found
#             along RAYPATH: floor, fabric, black, steel).
#   office-*  fixture office at 64x64 -ab 1 -ad 128 -as 32 (fewer ambient
#             samples, so that a test renders it in about a second):
#             -ae wall and -ai fabric.
#   alias-*   ambset-alias.rad (in test/data/ref, frozen by the stock
#             oconv) at 64x64 -ab 1 -ad 128 -as 32.  The list is tested
#             on the name a surface gives: -ae wall takes the cube only
#             (the room's walls name wall2, an alias of wall), -ae wall2
#             the walls, -ae dotted the block, and -ae dots (dotted's
#             pattern, which no surface names) nothing.
#
# Usage: RADBIN=.../rad/build/bin RADCBIN=.../radc/build/bin RADLIB=.../rad/build/lib \
#        test/ref/rpict-ambset.sh [fixtures] > test/data/ref/rpict-counts-ambset.tsv
# Made with Radiance commit bcffc2b52d99 (RADIANCE 6.1a).
set -e
: "${RADBIN:?set RADBIN to the stock build bin directory (oconv, genbox, xform)}"
: "${RADCBIN:?set RADCBIN to the counting build bin directory}"
: "${RADLIB:?set RADLIB to Radiance lib directory}"
FX=$(cd "${1:-../shared/fixtures}" && pwd)
REF=$(cd "$(dirname "$0")/../data/ref" && pwd)
RAYPATH=.:$RADLIB:$REF          # -aE's file is found along it
export RAYPATH
printf 'name\tscene\tcalls\tcells\tfullcells\ttests\tprimary\tshadow\tambient\tspecular\ttrans\tother\txres\tyres\toptions\n'
row() {     # name scene options...: a fixture's octree, or a scene of $REF
    name=$1 scene=$2
    shift 2
    if [ -f "$REF/$scene.rad" ]; then
        dir=$REF oct=$tmp/$scene.oct
    else
        dir=$FX/scenes oct=../octrees/$scene.oct
    fi
    out=$(cd "$dir" && nice -n 19 "$RADCBIN/rpict" "$@" "$oct" 2>&1 >"$tmp/pic")
    c=$(echo "$out" | sed -n 's/^RCOUNT calls= \([0-9]*\) cells= \([0-9]*\) fullcells= \([0-9]*\) tests= \([0-9]*\).*/\1\t\2\t\3\t\4/p')
    k=$(echo "$out" | sed -n 's/^RCOUNT_KIND primary= \([0-9]*\) shadow= \([0-9]*\) ambient= \([0-9]*\) specular= \([0-9]*\) trans= \([0-9]*\) other= \([0-9]*\).*/\1\t\2\t\3\t\4\t\5\t\6/p')
    res=$(head -c 4096 "$tmp/pic" | tr -c -d '[:print:]\n' \
          | sed -n 's/^-Y *\([0-9]*\) *+X *\([0-9]*\).*/\2\t\1/p' | head -1)
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$scene" "$c" "$k" "$res" "$*"
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
IV="-vp 0.5 0.5 1.6 -vd 1 0.8 -0.2 -vu 0 0 1 -vh 70 -vv 55 -x 128 -y 128 -ab 1"
OV="-vp 1 1 1.6 -vd 1 0.75 -0.1 -vu 0 0 1 -vh 70 -vv 55 -x 64 -y 64 -ab 1 -ad 128 -as 32"
(cd "$REF" && PATH=$RADBIN:$PATH "$RADBIN/oconv" -f ambset-alias.rad > "$tmp/ambset-alias.oct")
AV="-vp 0.5 0.5 1.5 -vd 1 0.8 -0.1 -vu 0 0 1 -vh 70 -vv 55 -x 64 -y 64 -ab 1 -ad 128 -as 32"
# shellcheck disable=SC2086
{
row inst-base inst $IV
row inst-ae-wall inst $IV -ae wall
row inst-ai-fabric inst $IV -ai fabric
row inst-ae-fabric inst $IV -ae fabric
row inst-ae-ai inst $IV -ae wall -ai fabric
row inst-aE inst $IV -ae wall -aE rpict-ambset-exclude.txt
row office-base office $OV
row office-ae-wall office $OV -ae wall
row office-ai-fabric office $OV -ai fabric
row alias-base ambset-alias $AV
row alias-ae-wall ambset-alias $AV -ae wall
row alias-ae-wall2 ambset-alias $AV -ae wall2
row alias-ae-dotted ambset-alias $AV -ae dotted
row alias-ae-dots ambset-alias $AV -ae dots
}
