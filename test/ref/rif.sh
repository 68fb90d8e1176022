#!/bin/sh
# rif.sh — remake test/data/rif/expect/ and test/data/rif/oct/ with
# Radiance's own rad: for each case of test/data/rif/CASES, in a fresh copy
# of test/data/rif, make the case's files (an octree with the oconv command
# rad prints, kept in oct/ with / as _; other files empty; ~NAME dated
# 2001-01-01), then record the standard output
# of `rad -n -e RIF ARGS` (expect/NAME.out) and its exit status
# (expect/STATUS).  mkillum's temporary file name (mktemp, different per
# run) is written as ilXXXXXX.
#
#   RADBIN=/path/to/radiance/bin test/ref/rif.sh
#
# RADBIN holds rad, oconv, getbbox and getinfo; RAYPATH is set to
# RADBIN/../lib; RADCOMMIT (optional) is the Radiance commit, recorded in
# expect/RADIANCE.  Takes half a minute.
set -eu
: "${RADBIN:?set RADBIN to the directory of Radiance's programs (rad, oconv, getbbox, getinfo)}"
here=$(cd "$(dirname "$0")/../data/rif" && pwd)
PATH=$RADBIN:$PATH
RAYPATH=.:$RADBIN/../lib
export PATH RAYPATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM

rm -rf "$here/expect" "$here/oct"
mkdir -p "$here/expect" "$here/oct"
status=$here/expect/STATUS
: >"$status"

grep -v '^#' "$here/CASES" | while read -r name rif files args; do
    [ -n "$name" ] || continue
    # a leading "-v VIEW" is rad's option, not an assignment
    opts=$(echo "$args" | sed -n 's/^\(-v [^ ]*\).*/\1/p')
    args=${args#"$opts"}
    d=$work/$name
    mkdir -p "$d"
    (cd "$here" && tar cf - --exclude=./CASES --exclude=./expect --exclude=./oct .) \
        | (cd "$d" && tar xf -)
    # the case's files, in order: octrees built, others empty, ~ = old
    for f in $(echo "$files" | tr , ' '); do
        [ "$f" = - ] && continue
        old=${f#\~}
        mkdir -p "$d/$(dirname "$old")"
        case $old in
        *.oct)
            (cd "$d" && eval "rad -n $rif $args" 2>/dev/null | sed -n 's/^	\(oconv .*\)/\1/p' \
                | head -1 >oconv.sh && sh oconv.sh && rm oconv.sh)
            cp "$d/$old" "$here/oct/$(echo "$old" | tr / _)" ;;
        *)
            : >"$d/$old" ;;
        esac
        [ "$old" = "$f" ] || touch -d 2001-01-01 "$d/$old"
    done
    rc=0
    (cd "$d" && eval "rad -n -e $opts $rif $args") >"$d.out" 2>"$d.err" || rc=$?
    sed 's/\( \)il[A-Za-z0-9]\{6\}\( \|$\)/\1ilXXXXXX\2/g' "$d.out" >"$here/expect/$name.out"
    echo "$name $rc" >>"$status"
done
{
    echo "made by test/ref/rif.sh with the stock rad, oconv, getbbox, getinfo of"
    rpict -version 2>&1 | head -1
    echo "Radiance commit: ${RADCOMMIT:-unknown (set RADCOMMIT)}"
} >"$here/expect/RADIANCE"
echo "$(wc -l <"$status") cases written to $here/expect"
