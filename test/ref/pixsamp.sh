#!/bin/sh
# pixsamp.sh -- remakes test/data/pixsamp/ (the reference of test/t_pixsamp.c)
# from a Radiance build: the pixel values rpict computes for two fixture
# views, and the primary counts of the counting rpict on the same views.
#
#   RADWORK=<WORKDIR of build-radiance.sh> sh test/ref/pixsamp.sh [fixtures dir]
#
# run in the project's top folder.  RADBIN, RADCBIN and RAYPATH default to
# RADWORK's stock bin, counting bin and lib.  Radiance: LBNL-ETA/Radiance
# master bcffc2b52d99 (RADIANCE 6.1a), built by ../shared/tools/build-radiance.sh
# (cmake Release, which on Linux compiles with -O3 -mavx2 -mfma).
#
# Why these options.  -ab 0 -dt 0 -st 1 -dv- make a pixel's value depend on
# its own ray only (no ambient cache, no shadow-test order, no random
# specular samples) and -pj 0 puts every sample at the pixel centre, so a
# pixel has the same value whichever -ps traced it.  rpict's primary count
# = shadow-cache start-up walks + pixel samples; the start-up is measured
# on a 1x1 picture (-pa 0: one sample) and subtracted.
#
# Why rpict's own values and not rtrace's.  rtrace normalises the direction
# it reads once more, which moves most pixel values by an ulp (6 345 of the
# 10 680 office pixels) and flips a few -pt tests: a sampler fed rtrace's
# values misses rpict's counts by a few samples.  So the values are logged
# by a copy of the stock rpict whose pixvalue() also writes x, y, R, G, B
# and the distance (6 floats) to $PIXLOG: one line changed, compiled with
# the stock flags, linked with the stock build's other objects.  At -ps 1
# it traces every pixel.  The values are kept as the hex bits of the
# floats, so the test reads back exactly the numbers rpict compared.
set -eu
: "${RADWORK:?the WORKDIR given to build-radiance.sh}"
RADBIN=${RADBIN:-$RADWORK/rad/build/bin}
RADCBIN=${RADCBIN:-$RADWORK/radc/build/bin}
RAYPATH=${RAYPATH:-.:$RADWORK/rad/build/lib}
export RAYPATH
FIX=${1:-../shared/fixtures}
OUT=test/data/pixsamp
OPTS="-ab 0 -dt 0 -st 1 -dv- -u-"
mkdir -p "$OUT"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

view_of() { grep "^$1 " "$FIX/views.txt" | cut -d' ' -f2-; }

primary() {     # rpict args... -> the counting build's primary count
    nice -n 19 "$RADCBIN/rpict" "$@" 2>"$tmp/err" >/dev/null
    sed -n 's/^RCOUNT_KIND primary= \([0-9]*\).*/\1/p' "$tmp/err"
}

# The stock rpict.c with pixvalue's return logging its result.
logging_rpict() {
    src=$RADWORK/rad/src/src
    objs=$RADWORK/rad/build/src/rt/CMakeFiles/rpict.dir
    log='{ double d_ = raydistance(\&thisray); static FILE *lf_;'
    log="$log"' if (!lf_ \&\& getenv("PIXLOG")) lf_ = fopen(getenv("PIXLOG"), "w");'
    log="$log"' if (lf_) { float r_[6]; r_[0] = x; r_[1] = y; r_[2] = colval(col,0);'
    log="$log"' r_[3] = colval(col,1); r_[4] = colval(col,2); r_[5] = d_;'
    log="$log"' fwrite(r_, sizeof r_, 1, lf_); } return(d_); }'
    sed "s|^	return(raydistance(&thisray));.*|	$log|" "$src/rt/rpict.c" > "$tmp/rpict_log.c"
    grep -q PIXLOG "$tmp/rpict_log.c" || { echo "rpict.c: pixvalue's return not found" >&2; exit 1; }
    cc -O3 -DNDEBUG -mavx2 -mfma -DNOSTEREO -D_FILE_OFFSET_BITS=64 -Dlinux \
        -I"$src/common" -I"$src/rt" -c "$tmp/rpict_log.c" -o "$tmp/rpict_log.o"
    cc -O3 "$objs/rpmain.c.o" "$tmp/rpict_log.o" "$objs/srcdraw.c.o" "$objs/duphead.c.o" \
        "$objs/persist.c.o" -o "$tmp/rpict" "$RADWORK/rad/build/src/rt/libradiance.a" \
        "$RADWORK/rad/build/src/common/librtrad.a" -lm 2>/dev/null
}

# Log records (x y R G B distance, floats) -> "X Y" and one pixel a line,
# rows top-down, the hex bits of R G B distance.
log_to_text() {
    python3 -c '
import struct, sys
b = open(sys.argv[1], "rb").read()
px = {}
for i in range(len(b) // 24):
    r = struct.unpack_from("<6f", b, 24 * i)
    px[int(r[0]), int(r[1])] = b[24 * i + 8:24 * i + 24]
X = max(k[0] for k in px) + 1
Y = max(k[1] for k in px) + 1
print(X, Y)
for y in range(Y - 1, -1, -1):
    for x in range(X):
        print(" ".join("%x" % w for w in struct.unpack("<4I", px[x, y])))
' "$1"
}

values() {      # NAME RES
    v=$(view_of "$1")
    rm -f "$tmp/log.bin"
    PIXLOG=$tmp/log.bin nice -n 19 "$tmp/rpict" $v -x "$2" -y "$2" -pj 0 -ps 1 $OPTS \
        "$FIX/octrees/$1.oct" > /dev/null
    {
        echo "# $1 $v -x $2 -y $2: rpict -pj 0 -ps 1 $OPTS, what its pixvalue() gave"
        echo "# one pixel a line, rows top-down: hex bits of the floats R G B distance"
        log_to_text "$tmp/log.bin"
    } > "$OUT/$1.txt"
}

# order NAME RES PS Z: the sequence of pixels the logging rpict traced, as
# its count and the FNV-1a 64 hash of the (x, y) pairs (int32 little-endian).
order() {
    v=$(view_of "$1")
    zopt=""
    [ "$4" = 1 ] && zopt="-z $tmp/z"
    rm -f "$tmp/log.bin"
    PIXLOG=$tmp/log.bin nice -n 19 "$tmp/rpict" $v -x "$2" -y "$2" -pj 0 -ps "$3" \
        $zopt $OPTS "$FIX/octrees/$1.oct" > /dev/null
    python3 -c '
import struct, sys
b = open(sys.argv[1], "rb").read()
h = 0xcbf29ce484222325
for i in range(len(b) // 24):
    x, y = struct.unpack_from("<2f", b, 24 * i)
    for byte in struct.pack("<2i", int(x), int(y)):
        h = ((h ^ byte) * 0x100000001b3) & 0xffffffffffffffff
print("%s\t%s\t%s\t%s\t%d\t%016x" % (sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5],
      len(b) // 24, h))
' "$tmp/log.bin" "$1" "$2" "$3" "$4"
}

counts() {      # NAME RES: one line per -ps/-pt/-z case
    v=$(view_of "$1")
    oct="$FIX/octrees/$1.oct"
    start=$(( $(primary $v -x 1 -y 1 -pa 0 $OPTS "$oct") - 1 ))
    for ps in 1 2 3 4 6 8 16; do one "$1" "$2" "$ps" .05 0; done
    for ps in 2 4 6; do
        for pt in 0 .02 .1 .2 .5; do one "$1" "$2" "$ps" "$pt" 0; done
    done
    for ps in 2 3 4 6 8; do one "$1" "$2" "$ps" .05 1; done
}

one() {         # NAME RES PS PT Z
    zopt=""
    [ "$5" = 1 ] && zopt="-z $tmp/z"
    n=$(primary $v -x "$2" -y "$2" -pj 0 -ps "$3" -pt "$4" $zopt $OPTS "$oct")
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$n" "$start"
}

logging_rpict
values office 120
values prims 80
{
    echo "# the logging rpict's pixel samples at -pt .05 (see order() above)"
    printf 'scene\tres\tps\tz\tsamples\tfnv1a64\n'
    for ps in 1 2 4 8; do order office 120 $ps 0; done
    order office 120 6 1
    for ps in 3 6 16; do order prims 80 $ps 0; done
    order prims 80 4 1
} > "$OUT/order.tsv"
{
    echo "# rpict VIEW -x RES -y RES -pj 0 -ps PS -pt PT [-z file] $OPTS NAME.oct"
    echo "# (counting build); start = primary of -x 1 -y 1 -pa 0 minus its one pixel"
    printf 'scene\tres\tps\tpt\tz\tprimary\tstart\n'
    counts office 120
    counts prims 80
} > "$OUT/counts.tsv"
