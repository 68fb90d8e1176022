#!/bin/sh
# rif_grid.sh — remake test/data/rif/GRID: the checksum (POSIX cksum: CRC
# and byte count) of what the stock `rad -n -e p.rif SETTINGS` prints for
# every combination of the qualitative variables, run in a copy of
# test/data/rif without octree (the cube comes from getbbox).  A line is
#
#   QDVPZIA crc bytes
#
# Q D V: QUALITY DETAIL VARIABILITY (L M H); P: PENUMBRAS (T F);
# Z: ZONE (I = 'I -5 5 -5 5 0 3', E = 'E -6 6 -6 6 -2 5', - = absent);
# I: INDIRECT (0 1 2); A: 0 = RESOLUTION=256, 1 = AMBFILE=g.amb and
# RESOLUTION='300 200', 2 = AMBFILE=g.amb and RESOLUTION='640 480 1.2'.
# 1458 rad runs: a few minutes.
#
#   RADBIN=/path/to/radiance/bin test/ref/rif_grid.sh
set -eu
: "${RADBIN:?set RADBIN to the directory of Radiance's programs (rad, getbbox)}"
here=$(cd "$(dirname "$0")/../data/rif" && pwd)
PATH=$RADBIN:$PATH
RAYPATH=.:$RADBIN/../lib
export PATH RAYPATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
(cd "$here" && tar cf - --exclude=./CASES --exclude=./expect --exclude=./oct --exclude=./GRID .) \
    | (cd "$work" && tar xf -)
out=$here/GRID
{
    echo "# QDVPZIA crc bytes: cksum of rad -n -e p.rif with these settings (test/ref/rif_grid.sh)"
    for q in L M H; do for d in L M H; do for v in L M H; do for p in T F; do
    for z in I E -; do for i in 0 1 2; do for a in 0 1 2; do
        case $z in
        I) zone="ZONE=I -5 5 -5 5 0 3" ;;
        E) zone="ZONE=E -6 6 -6 6 -2 5" ;;
        -) zone= ;;
        esac
        case $a in
        0) amb= res="RESOLUTION=256" ;;
        1) amb="AMBFILE=g.amb" res="RESOLUTION=300 200" ;;
        2) amb="AMBFILE=g.amb" res="RESOLUTION=640 480 1.2" ;;
        esac
        set -- "QUALITY=$q" "DETAIL=$d" "VARIABILITY=$v" "PENUMBRAS=$p" "INDIRECT=$i" "$res"
        [ -n "$zone" ] && set -- "$@" "$zone"
        [ -n "$amb" ] && set -- "$@" "$amb"
        sum=$(cd "$work" && rad -n -e p.rif "$@" 2>/dev/null | cksum)
        echo "$q$d$v$p$z$i$a $sum"
    done; done; done; done; done; done; done
} >"$out"
echo "$(grep -vc '^#' "$out") combinations written to $out"
