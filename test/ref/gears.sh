#!/bin/sh
# Remake test/data/gears/SHA256: real oconv's octrees of the SPD gears
# scene and of the small cut of it kept in test/data/gears/gears_cut.rad.
#   RADBIN  directory of the stock Radiance binaries (LBNL-ETA/Radiance bcffc2b)
#   RADSRC  Radiance's source tree (for src/cv/nff2rad.c and src/common)
#   RADLIB  Radiance's built librtrad.a
#   SPDSRC  src/ of erich666/StandardProceduralDatabases (5c860e2)
# The full scene is `gears -s 4 -r 1 | nff2rad` (9,351 objects, 1.6 MB),
# too big to ship; its hashes are kept so a copy made this way can be checked.
# gears_cut.rad is three polygons of `gears -s 2` (p878, p889, p890, with
# the lights and materials) on which a strict, unfused face set-up put
# polygon p889 (object 18), a tooth side, out of a cell that oconv lists.
# prismgears.rad makes gears of the same kind with !genprism | xform lines
# (Radiance's genprism and xform, found on PATH, for the reference).
set -e
: "${RADBIN:?}" "${RADSRC:?}" "${RADLIB:?}" "${SPDSRC:?}"
here=$(cd "$(dirname "$0")/../data/gears" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$SPDSRC"/*.c "$SPDSRC"/*.h "$work"/
cat > "$work/compat.h" <<'H'
#include <stdio.h>
#define sscanf_s(s, f, ...) sscanf(s, f, __VA_ARGS__)
#define sprintf_s(b, n, ...) snprintf(b, n, __VA_ARGS__)
#define fopen_s(pf, n, m) (*(pf) = fopen(n, m), 0)
H
(cd "$work" && cc -O2 -w -include compat.h -o gears gears.c drv_null.c libini.c libinf.c \
    libpr1.c libpr2.c libpr3.c libply.c libdmp.c libvec.c libtx.c -lm)
cc -O2 -w -I"$RADSRC/src/common" -o "$work/nff2rad" "$RADSRC/src/cv/nff2rad.c" "$RADLIB" -lm
"$work/gears" -s 4 -r 1 | "$work/nff2rad" > "$work/gears.rad"
body() {    # sha256 of an octree's bytes after its information header, and its size
    n=$(grep -abm1 '^$' "$1" | cut -d: -f1)
    echo "$(tail -c +$((n + 2)) "$1" | sha256sum | cut -c1-64) $(wc -c < "$1")"
}
{
    echo "# sha256-after-header size name (oconv -f -n N scene.rad)"
    for scene in "$here/gears_cut.rad" "$here/prismgears.rad" "$work/gears.rad"; do
        b=$(basename "$scene" .rad)
        for n in 2 4 6 10 16; do
            (cd "$(dirname "$scene")" && PATH="$RADBIN:$PATH" oconv -f -n $n "$scene") > "$work/o.oct"
            echo "$(body "$work/o.oct") $b.n$n"
        done
    done
} > "$here/SHA256"
cat "$here/SHA256"
