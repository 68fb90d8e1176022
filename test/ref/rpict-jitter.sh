#!/bin/sh
# rpict-jitter.sh — remakes rpict-jitter.tsv: the counting rpict's walks for
# the fixture rows whose counts hang on a few rare primary samples (chair:
# a rough-steel reflection that slips into the open bottom of the post
# tube bounces there up to -lr times, with an ambient hemisphere at each
# bounce; cmds: about 20 hemispheres in all, at the few primary samples
# that meet its thin objects), rerun with -pj from .52 to .82, so that
# rpict's own spread of counts under pixel jitter is known.  Same command as the fixture table
# (../shared/fixtures/rpict-counts.tsv) plus -pj.
#
# Usage: RADCBIN=.../radc/build/bin RADLIB=.../rad/build/lib \
#        test/ref/rpict-jitter.sh [fixtures] > test/ref/rpict-jitter.tsv
# Made with Radiance commit bcffc2b52d99 (RADIANCE 6.1a).
set -e
: "${RADCBIN:?set RADCBIN to the counting build bin directory}"
: "${RADLIB:?set RADLIB to Radiance lib directory}"
FX=$(cd "${1:-../shared/fixtures}" && pwd)
RAYPATH=.:$RADLIB
export RAYPATH
printf 'scene\tset\tres\tpj\tcalls\tcells\tfullcells\ttests\tprimary\tshadow\tambient\tspecular\ttrans\tother\n'
row() {     # scene set res options...
    scene=$1 set=$2 res=$3
    shift 3
    view=$(grep "^$scene " "$FX/views.txt" | cut -d' ' -f2-)
    for pj in 0.52 0.54 0.56 0.58 0.60 0.62 0.64 0.66 0.68 0.70 0.72 0.74 0.76 0.78 0.80 0.82; do
        # shellcheck disable=SC2086
        out=$(cd "$FX/scenes" && nice -n 19 "$RADCBIN/rpict" $view -x "$res" -y "$res" "$@" \
              -pj "$pj" "../octrees/$scene.oct" 2>&1 >/dev/null)
        c=$(echo "$out" | sed -n 's/^RCOUNT calls= \([0-9]*\) cells= \([0-9]*\) fullcells= \([0-9]*\) tests= \([0-9]*\).*/\1\t\2\t\3\t\4/p')
        k=$(echo "$out" | sed -n 's/^RCOUNT_KIND primary= \([0-9]*\) shadow= \([0-9]*\) ambient= \([0-9]*\) specular= \([0-9]*\) trans= \([0-9]*\) other= \([0-9]*\).*/\1\t\2\t\3\t\4\t\5\t\6/p')
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$scene" "$set" "$res" "$pj" "$c" "$k"
    done
}
row chair b 128 -ab 1
row chair c 64 -ab 2 -aa .15 -ar 128 -ad 1024 -as 256
row cmds b 128 -ab 1
row cmds c 64 -ab 2 -aa .15 -ar 128 -ad 1024 -as 256
