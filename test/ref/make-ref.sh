#!/bin/sh
# make-ref.sh — remake the rpict reference tables in test/data/ref/.
#
# Run from the top of the worktree:
#
#   RADBIN=.../rad/build/bin RADCBIN=.../radc/build/bin test/ref/make-ref.sh
#
# RADBIN   stock Radiance binaries (oconv, rpict): the CPU-time tables
# RADCBIN  counting rpict (prints RCOUNT lines): the ray-count tables
# RAYCOST  raycost binary for the five models (default ./raycost)
# FIXTURES the fixture folder (default ../shared/fixtures)
# OUT      where the tables go (default test/data/ref)
# WORK     scratch folder for models and octrees (default: a new temp dir)
# LIMIT    CPU seconds above which a run is skipped (default 300)
# PHASES, SCENES  optional: a subset of the runs (see their defaults below)
# NORUN    if set, run nothing: log the runs not yet made as "notrun" with
#          their estimates (for a session out of time; a later run makes them)
# RETRY    if set, try the runs skipped on a lower bound only (see retryable)
# RADGIT   optional: Radiance git dir, to record its commit
#
# The runs go one at a time under nice -n 19, cheapest option sets and
# resolutions first.  A run's cost is estimated as four times that of the
# same scene and set at half the resolution (set c is probed at 32 and 64 for
# that); a run estimated above LIMIT is skipped and logged with its
# estimate.  A probe (under 128) is skipped when the run it is for would
# be, and killed past LIMIT * (RES/128)^2.  Other runs are killed past
# 1.5 LIMIT.
# Re-running the script resumes: runs already in rpict-runs.tsv are kept.

set -u
here=$(cd "$(dirname "$0")" && pwd)
: "${RADBIN:?set RADBIN to the stock Radiance bin folder}"
: "${RADCBIN:?set RADCBIN to the counting Radiance bin folder}"
RAYCOST=${RAYCOST:-./raycost}
FIXTURES=${FIXTURES:-../shared/fixtures}
OUT=${OUT:-test/data/ref}
LIMIT=${LIMIT:-300}
WORK=${WORK:-$(mktemp -d "${TMPDIR:-/tmp}/radref.XXXXXX")}
RAYPATH=${RAYPATH:-.:$RADBIN/../lib}
export RAYPATH
case $RAYCOST in /*) ;; *) RAYCOST=$(pwd)/$RAYCOST ;; esac
case $FIXTURES in /*) ;; *) FIXTURES=$(pwd)/$FIXTURES ;; esac
mkdir -p "$OUT" "$WORK" || exit 1

CPUTIME=$WORK/cputime
export CPUTIME
cc -O2 -std=c11 -o "$CPUTIME" "$here/cputime.c" || exit 1

MODELS="office conference crate balls teapot"
FIXSCENES="prims office balls cmds chair inst terrain"
# Cheap first: by option set and resolution, then by scene size.
PHASES=${PHASES:-"128:a 128:e 128:d 128:b 32:c 256:a 256:e 256:d 256:b 64:c 128:c 256:c
        1024x768:a 1024x768:e 1024x768:b 1024x768:d 1024x768:c"}
SCENES=${SCENES:-"fixture:cmds fixture:chair fixture:inst fixture:prims fixture:terrain
        fixture:balls model:teapot model:balls fixture:office model:office
        model:conference model:crate"}

COUNTHDR="scene	set	res	calls	cells	fullcells	tests	primary	shadow	ambient	specular	trans	other	xres	yres"
CPUHDR="scene	set	res	xres	yres	user_s	sys_s	cpu_s	wall_s"
RUNHDR="source	scene	set	res	build	status	cpu_s	est_cpu_s	wall_s	command"
RUNS=$OUT/rpict-runs.tsv

options() {
    case $1 in
    a) echo "-ab 0" ;;
    b) echo "-ab 1" ;;
    c) echo "-ab 2 -aa .15 -ar 128 -ad 1024 -as 256" ;;
    d) echo "-ab 1 -aa 0 -ad 64 -as 0 -ps 1" ;;
    e) echo "-ab 0 -ps 1 -dt 0 -ds 0 -dr 0" ;;
    esac
}

start_table() {  # file header
    [ -s "$1" ] || printf '%s\n' "$2" >"$1"
}

sha_after_header() {  # the octree's bytes after its information header
    python3 -c '
import hashlib, sys
d = open(sys.argv[1], "rb").read()
print(hashlib.sha256(d[d.index(b"\n\n") + 2:]).hexdigest())' "$1"
}

# The five models: scene text from raycost, octree from real oconv, and
# the check that raycost's own oconv writes the same octree.
make_models() {
    t=$OUT/models.tsv.new  # renamed when complete: a reader never sees half
    printf 'model\trad_sha256\toct_sha256_after_header\toct_bytes\traycost_oconv_same\tview\n' >"$t"
    for m in $MODELS; do
        "$RAYCOST" model "$m" -o "$WORK/$m.rad" || exit 1
        "$RAYCOST" model "$m" --view >"$WORK/$m.vf" || exit 1
        (cd "$WORK" && "$RADBIN/oconv" -f "$m.rad" >"$m.oct") || exit 1
        (cd "$WORK" && "$RAYCOST" oconv -f "$m.rad" >"$m.rc.oct") || exit 1
        a=$(sha_after_header "$WORK/$m.oct")
        b=$(sha_after_header "$WORK/$m.rc.oct")
        same=no; [ "$a" = "$b" ] && same=yes
        r=$(sha256sum <"$WORK/$m.rad" | cut -d' ' -f1)
        n=$(wc -c <"$WORK/$m.oct" | tr -d ' ')
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$m" "$r" "$a" "$n" "$same" "$(cat "$WORK/$m.vf")" >>"$t"
    done
    mv -f "$t" "$OUT/models.tsv"
}

describe_machine() {
    {
        printf 'nproc\t%s\n' "$(nproc)"
        printf 'cpu\t%s\n' "$(grep -m1 '^model name' /proc/cpuinfo | sed 's/^[^:]*: *//')"
        printf 'mhz\t%s\n' "$(grep -m1 '^cpu MHz' /proc/cpuinfo | sed 's/^[^:]*: *//')"
        printf 'cache\t%s\n' "$(grep -m1 '^cache size' /proc/cpuinfo | sed 's/^[^:]*: *//')"
        printf 'memory_kb\t%s\n' "$(awk '/^MemTotal/ { print $2 }' /proc/meminfo)"
        printf 'kernel\t%s\n' "$(uname -sr)"
        printf 'date\t%s\n' "$(date -u +%Y-%m-%d)"
    } >"$OUT/machine.txt"
    {
        printf 'rpict -version\t%s\n' "$("$RADBIN/rpict" -version 2>&1)"
        if [ -n "${RADGIT:-}" ]; then
            # master is what build-radiance.sh builds; the copy's default branch
            # may be an unrelated import
            printf 'commit\t%s (%s: what ../shared/tools/build-radiance.sh builds; the copy'"'"'s default branch is an unrelated import)\n' \
                "$(git -C "$RADGIT" log -1 --format='%H %ad %s' --date=short "${RADREV:-master}")" "${RADREV:-master}"
        fi
    } >"$OUT/radiance.txt"
}

# Where a scene's octree lives and what view it has.
scene_dir() { [ "$1" = model ] && echo "$WORK" || echo "$FIXTURES/scenes"; }
scene_oct() { [ "$1" = model ] && echo "$2.oct" || echo "../octrees/$2.oct"; }
scene_view() {
    if [ "$1" = model ]; then cat "$WORK/$2.vf"
    else awk -v s="$2" '$1 == s { $1 = ""; sub(/^ /, ""); print }' "$FIXTURES/views.txt"; fi
}

# Field FIELD of the last run log row for source scene set res build
# ("" if none).
logged() {
    [ -f "$RUNS" ] || return 0
    awk -F'\t' -v s="$1" -v n="$2" -v o="$3" -v r="$4" -v b="$5" -v f="$6" \
        '$1 == s && $2 == n && $3 == o && $4 == r && $5 == b { v = $f }
         END { print v }' "$RUNS"
}

# The x resolution of RES (N or WxH).
xres_of() { echo "${1%x*}"; }

# Estimated CPU seconds of a run, from the one at half the resolution
# (for WxH, from the run at 256 scaled by pixels, halved for the ambient
# sets b and c whose cache grows slower than the pixels).
estimate() {  # source scene set res -> seconds or "-"
    case $4 in
    *x*) h=256 f=$(awk -v r="$4" -v o="$3" 'BEGIN { split(r, a, "x")
             f = a[1] * a[2] / 65536; if (o == "b" || o == "c") f /= 2; printf "%g", f }') ;;
    *)   h=$(($4 / 2)) f=4 ;;
    esac
    st=$(logged "$1" "$2" "$3" "$h" count 6)
    case $st in
    done)    awk -v c="$(logged "$1" "$2" "$3" "$h" count 7)" -v f="$f" 'BEGIN { printf "%.1f", f * c }' ;;
    skipped|killed|notrun) timesf "$(logged "$1" "$2" "$3" "$h" count 8)" "$f" ;;
    *)       echo - ;;
    esac
}

# ">N" (a run killed at its ceiling) counts as over the limit.
# F times an estimate, keeping "-" (none) and ">" (at least).
timesf() {
    case $1 in
    -)    echo - ;;
    ">"*) awk -v c="${1#>}" -v f="$2" 'BEGIN { printf ">%.1f", f * c }' ;;
    *)    awk -v c="$1" -v f="$2" 'BEGIN { printf "%.1f", f * c }' ;;
    esac
}
times4() { timesf "$1" 4; }

over_limit() {
    case $1 in ">"*) return 0 ;; esac
    awk -v e="$1" -v l="$LIMIT" 'BEGIN { exit !(e != "-" && e + 0 > l + 0) }'
}

cheap_run() {  # runone row: done and under 2 CPU seconds
    printf '%s\n' "$1" | awk -F'\t' '{ exit !($1 == "done" && $4 + $5 < 2) }'
}

# With RETRY set, a run at 128 that was skipped on a lower bound
# only (">N", from a probe killed at its ceiling) is tried, killed past
# LIMIT: set c's cost grows far less than four times per doubling.  So is
# a run at 128 or more killed at a ceiling under LIMIT.
# A skipped stock run is tried once its counting run is made, under LIMIT.
retryable() {
    [ -n "${RETRY:-}" ] || return 1
    if [ "$5" = stock ]; then
        [ "$(logged "$1" "$2" "$3" "$4" count 6)" = done ] &&
            ! over_limit "$(logged "$1" "$2" "$3" "$4" count 7)"
        return
    fi
    [ "$4" = 128 ] || return 1
    case $(logged "$@" 8) in ">"*) return 0 ;; esac
    return 1
}

log_run() {  # source scene set res build status cpu est wall command
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$@" >>"$RUNS"
}

# One build's run of one scene, set and resolution, logged and tabled.
run() {  # source scene set res build est
    src=$1 sc=$2 opt=$3 res=$4 build=$5 est=$6
    retry=
    case $(logged "$src" "$sc" "$opt" "$res" "$build" 6) in
    ""|notrun) ;;
    skipped) retryable "$src" "$sc" "$opt" "$res" "$build" || return 0
             retry=1 ;;
    killed)  [ -n "${RETRY:-}" ] && [ "$(xres_of "$res")" -ge 128 ] && ! over_limit \
                 "$(logged "$src" "$sc" "$opt" "$res" "$build" 7)" || return 0
             retry=1 ;;
    *) return 0 ;;
    esac
    if [ "$build" = count ]; then bin=$RADCBIN/rpict; else bin=$RADBIN/rpict; fi
    view=$(scene_view "$src" "$sc") opts=$(options "$opt")
    oct=$(scene_oct "$src" "$sc")
    cmd="rpict $view -x $(xres_of "$res") -y ${res#*x} $opts $oct"
    if [ -z "$retry" ] && { over_limit "$est" ||
                            { [ "$(xres_of "$res")" -lt 128 ] && over_limit "$(times4 "$est")"; }; }; then
        log_run "$src" "$sc" "$opt" "$res" "$build" skipped - "$est" - "$cmd"
        return 0
    fi
    if [ -n "${NORUN:-}" ]; then
        [ "$(logged "$src" "$sc" "$opt" "$res" "$build" 6)" = notrun ] ||
            log_run "$src" "$sc" "$opt" "$res" "$build" notrun - "$est" - "$cmd"
        return 0
    fi
    # A probe may cost no more than the 128 run it is for would allow:
    # ambient sampling makes set c cost far more than its pixels suggest.
    # Other runs get 1.5 LIMIT: estimates may be low, and skipping already
    # keeps the expected cost under LIMIT.
    cap=$(awk -v l="$LIMIT" -v e="$est" -v r="$(xres_of "$res")" 'BEGIN {
              c = (r < 128 && e != "-") ? 1.2 * e + 10 : 1.5 * l
              m = (r < 128) ? l * (r / 128) * (r / 128) : 1.5 * l
              printf "%d", (c > m) ? m + 1 : c }')
    [ -n "$retry" ] && cap=$LIMIT
    row=$(sh "$here/runone.sh" "$bin" "$(scene_dir "$src")" "$oct" "$res" "$view" "$opts" "$cap")
    # A stock run under 2 s is mostly start-up and noise on a shared
    # machine: it is run three times and the least CPU kept.
    reps=1
    while [ "$build" = stock ] && [ $reps -lt 3 ] && cheap_run "$row"; do
        again=$(sh "$here/runone.sh" "$bin" "$(scene_dir "$src")" "$oct" "$res" "$view" "$opts" "$cap")
        row=$(printf '%s\n%s\n' "$row" "$again" | awk -F'\t' '
              $1 == "done" && (best == "" || $4 + $5 < min) { min = $4 + $5; best = $0 }
              END { print best }')
        reps=$((reps + 1))
    done
    set -- $row
    st=$1 xres=$2 yres=$3 user=$4 sys=$5 wall=$6
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.6f", u + s }')
    [ "$st" = killed ] && est=">$cpu"
    log_run "$src" "$sc" "$opt" "$res" "$build" "$st" "$cpu" "$est" "$wall" "$cmd"
    [ "$st" = done ] || return 0
    if [ "$build" = count ]; then
        shift 6
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' \
            "$sc" "$opt" "$res" "$@" "$xres" "$yres" >>"$OUT/rpict-counts-${src}s.tsv"
    else
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$sc" "$opt" "$res" "$xres" "$yres" \
            "$user" "$sys" "$cpu" "$wall" >>"$OUT/rpict-cpu-${src}s.tsv"
    fi
}

make_models
describe_machine
for src in model fixture; do
    start_table "$OUT/rpict-counts-${src}s.tsv" "$COUNTHDR"
    start_table "$OUT/rpict-cpu-${src}s.tsv" "$CPUHDR"
done
start_table "$RUNS" "$RUNHDR"

for phase in $PHASES; do
    res=${phase%:*} opt=${phase#*:}
    for s in $SCENES; do
        src=${s%%:*} sc=${s#*:}
        run "$src" "$sc" "$opt" "$res" count "$(estimate "$src" "$sc" "$opt" "$res")"
        [ "$(xres_of "$res")" -ge 128 ] || continue
        # The stock rpict costs at most what the counting one did.
        case $(logged "$src" "$sc" "$opt" "$res" count 6) in
        done) run "$src" "$sc" "$opt" "$res" stock "$(logged "$src" "$sc" "$opt" "$res" count 7)" ;;
        *)    run "$src" "$sc" "$opt" "$res" stock "$(logged "$src" "$sc" "$opt" "$res" count 8)" ;;
        esac
    done
done
echo "make-ref: done; tables in $OUT"
