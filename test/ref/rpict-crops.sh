#!/bin/sh
# rpict-crops.sh — remakes rpict-counts-crops.tsv: the counting rpict's walks
# for small parts of a fixture view rendered at the pixel density of the
# full 1024x768 picture (a narrower -vh/-vv shifted by -vs/-vl), so that a
# full-size effect can be checked in about a second.  One row per crop:
#
#   prims-bubble  fixture prims, -ab 1 (set b), the part of its 1024x768
#                 view (984x768 after rpict's aspect) from -0.8 to -0.6 of
#                 the half-width and 0 to 0.4 of the half-height: the water
#                 bubble (a dielectric seen from its inside medium) and what
#                 its refracted rays reach.  The full picture's rays were
#                 -13.8 % of rpict's before dielectric media were modelled;
#                 this crop's were -25.5 % (specular and trans -43 %).
#
# Usage: RADCBIN=.../radc/build/bin RADLIB=.../rad/build/lib \
#        test/ref/rpict-crops.sh [fixtures] > test/data/ref/rpict-counts-crops.tsv
# Made with Radiance commit bcffc2b52d99 (RADIANCE 6.1a).
set -e
: "${RADCBIN:?set RADCBIN to the counting build bin directory}"
: "${RADLIB:?set RADLIB to Radiance lib directory}"
FX=$(cd "${1:-../shared/fixtures}" && pwd)
RAYPATH=.:$RADLIB
export RAYPATH
printf 'name\tscene\tcalls\tcells\tfullcells\ttests\tprimary\tshadow\tambient\tspecular\ttrans\tother\txres\tyres\toptions\n'
row() {     # name scene options...
    name=$1 scene=$2
    shift 2
    # shellcheck disable=SC2086
    out=$(cd "$FX/scenes" && nice -n 19 "$RADCBIN/rpict" "$@" "../octrees/$scene.oct" \
          2>&1 >"$tmp/pic")
    c=$(echo "$out" | sed -n 's/^RCOUNT calls= \([0-9]*\) cells= \([0-9]*\) fullcells= \([0-9]*\) tests= \([0-9]*\).*/\1\t\2\t\3\t\4/p')
    k=$(echo "$out" | sed -n 's/^RCOUNT_KIND primary= \([0-9]*\) shadow= \([0-9]*\) ambient= \([0-9]*\) specular= \([0-9]*\) trans= \([0-9]*\) other= \([0-9]*\).*/\1\t\2\t\3\t\4\t\5\t\6/p')
    # the picture's final size, from its resolution line (-Y h +X w)
    res=$(head -c 4096 "$tmp/pic" | tr -c -d '[:print:]\n' \
          | sed -n 's/^-Y *\([0-9]*\) *+X *\([0-9]*\).*/\2\t\1/p' | head -1)
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$scene" "$c" "$k" "$res" "$*"
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
row prims-bubble prims -vp 8 -7 4 -vd -1 1 -0.45 -vu 0 0 1 -vh 5.34 -vv 8.33 -vs -3.5 -vl 0.5 \
    -x 98 -y 154 -ab 1
