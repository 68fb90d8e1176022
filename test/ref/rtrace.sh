#!/bin/sh
# rtrace.sh — reference counts for `raycost trace --rtrace`: sensor grids
# on fixture scenes and the built-in conference model traced by a counting
# build of Radiance's rtrace.
#
#   RADBIN=.../rad/build/bin RADCBIN=.../radc/build/bin test/ref/rtrace.sh [grids|counts|cpu|models|conference|all]
#
# grids:  writes test/data/rtrace/<scene>.pts (ox oy oz dx dy dz, one line a
#         point) from fixed rules (awk only, except terrain: its ground
#         height comes from the stock rtrace -op straight down) and
#         test/data/rtrace/<scene>.view.pts (vwrays of views.txt's view;
#         for conference, of models.tsv's view);
# counts: runs every case of cases() below with the counting rtrace and writes
#         test/data/ref/rtrace-counts.tsv: case, scene, options, input, then
#         RCOUNT's calls cells fullcells tests and calls by kind;
# cpu:    runs the same cases with the STOCK rtrace (RADBIN) under nice -n 19,
#         one at a time, CPU seconds from the child's rusage (cputime.c), and
#         writes test/data/ref/rtrace-cpu.tsv: case, scene, options, input,
#         status (done or skipped), user_s, sys_s, cpu_s, wall_s, command.
#         A case whose counting run took more than CPU_MAX (default 120)
#         seconds is skipped and listed as such; runs under 2 s are run
#         three times, longer ones LONG_TRIES (default 2), the least CPU kept;
# models: `raycost calibrate --rtrace` with the stock rtrace on the built-in
#         models (their sensor grids and view rays, written by `raycost
#         calibrate --rtrace rtrace --inputs DIR`), under nice -n 19, into
#         test/data/ref/rtrace-cpu-models.tsv: model, options, input,
#         input_rays, cpu_s, command; MODEL_PASSES (default 2) calibrations,
#         each run's least CPU kept.
# conference: the rows of the built-in conference model only (its grids,
#         counts and cpu), leaving every other row as it is.
# counts and cpu keep the rows already in their tables (remove a table to
# remake it whole; SCENES="cmds terrain" limits a run to those scenes).
# The model scenes (MODEL_SCENES) are traced in octrees made anew in
# MODELWORK: `raycost model NAME` (RAYCOST, default ./raycost; its text
# must hash as test/data/ref/models.tsv says) and the stock `oconv -f`.
# Run from the top of the worktree; FIXTURES defaults to ../shared/fixtures.
set -eu
FIX=${FIXTURES:-../shared/fixtures}
: "${RADBIN:?set RADBIN to the stock Radiance bin folder}"
: "${RADCBIN:?set RADCBIN to the counting Radiance bin folder}"
export RAYPATH=".:${RADBIN%/bin}/lib"
OUT=test/data/rtrace
TSV=test/data/ref/rtrace-counts.tsv
MODEL_SCENES=conference
MWORK=${MODELWORK:-${TMPDIR:-/tmp}/rtrace-ref-models}
what=${1:-all}

is_model() {
    case " $MODEL_SCENES " in *" $1 "*) return 0 ;; esac
    return 1
}

# the octree a scene is traced in
octree() {
    if is_model "$1"; then echo "$MWORK/$1.oct"; else echo "$FIX/octrees/$1.oct"; fi
}

# column $2 of models.tsv's row for model $1
model_ref() {
    awk -F'\t' -v m="$1" -v c="$2" '$1 == m { print $c }' test/data/ref/models.tsv
}

# A model's scene text and its octree from the stock oconv, in MWORK, once a
# run; both checked against models.tsv (the tables hold for that model only).
made=" "
make_model_octree() {
    case $made in *" $1 "*) return 0 ;; esac
    mkdir -p "$MWORK"
    "${RAYCOST:-./raycost}" model "$1" -o "$MWORK/$1.rad"
    sum=$(sha256sum < "$MWORK/$1.rad" | cut -d' ' -f1)
    if [ "$sum" != "$(model_ref "$1" 2)" ]; then
        echo "rtrace.sh: model $1: text differs from test/data/ref/models.tsv's" >&2
        exit 1
    fi
    (cd "$MWORK" && "$RADBIN/oconv" -f "$1.rad" > "$1.oct")
    sum=$(python3 -c 'import hashlib, sys
d = open(sys.argv[1], "rb").read()
print(hashlib.sha256(d[d.index(b"\n\n") + 2:]).hexdigest())' "$MWORK/$1.oct")
    if [ "$sum" != "$(model_ref "$1" 3)" ]; then
        echo "rtrace.sh: model $1: octree differs from test/data/ref/models.tsv's" >&2
        exit 1
    fi
    made="$made$1 "
}

# grid X0 X1 NX Y0 Y1 NY Z: an NX x NY grid of points at height Z facing up
grid() {
    awk -v x0="$1" -v x1="$2" -v nx="$3" -v y0="$4" -v y1="$5" -v ny="$6" -v z="$7" 'BEGIN {
        for (j = 0; j < ny; j++) for (i = 0; i < nx; i++)
            printf "%.4f %.4f %.4f 0 0 1\n", x0 + (x1 - x0) * (i + .5) / nx,
                   y0 + (y1 - y0) * (j + .5) / ny, z }'
}

make_grids() {
    mkdir -p $OUT
    grid 0 24 48 0 18.29 36 0.8 > $OUT/office.pts          # desk height, 1 728 points
    head -300 $OUT/office.pts > $OUT/office.first300.pts    # its first 300 points
    grid -4 8 40 -4 5 30 0.8 > $OUT/cmds.pts                # table height, 1 200 points
    grid -11.5 11.5 46 -11.5 11.5 46 -0.4 > $OUT/balls.pts  # 0.1 above the ground, 2 116
    # terrain: 0.1 above the height field, found by a ray straight down
    grid -9.9 9.9 45 -9.9 9.9 45 10 | awk '{print $1, $2, $3, 0, 0, -1}' |
        "$RADBIN/rtrace" -h -op "$FIX/octrees/terrain.oct" |
        awk '{printf "%.4f %.4f %.4f 0 0 1\n", $1, $2, $3 + 0.1}' > $OUT/terrain.pts   # 2 025
    for s in office cmds balls terrain; do
        v=$(awk -v s=$s '$1 == s { $1 = ""; print }' "$FIX/views.txt")
        view_rays $v > $OUT/$s.view.pts
    done
    make_conference_grids
}

view_rays() {
    "$RADBIN/vwrays" "$@" -x 48 -y 48 | awk '{ printf "%.6g %.6g %.6g %.6g %.6g %.6g\n", $1, $2, $3, $4, $5, $6 }'
}

# The conference hall (models/conference.c at -s 1: 22.0 x 35.8 m, the stage's
# front at y 29.8, seat rows every 0.95 m from y 25.8 south): 44 x 31 points
# 0.75 m above the floor over the seating floor, x 0.25-21.75 every 0.5 m,
# one row of points over each row of seats (y 0.15 + 0.95 j, over the
# cushions and clear of the backrests, which stand 0.22-0.3 m behind) (1 364).
make_conference_grids() {
    awk 'BEGIN { for (j = 0; j < 31; j++) for (i = 0; i < 44; i++)
        printf "%.4f %.4f %.4f 0 0 1\n", 0.25 + 0.5 * i, 0.15 + 0.95 * j, 0.75 }' > $OUT/conference.pts
    head -88 $OUT/conference.pts > $OUT/conference.first88.pts   # its first two rows
    # the view is models.tsv's word list
    # shellcheck disable=SC2046
    view_rays $(model_ref conference 6) > $OUT/conference.view.pts
}

HB="-ab 2 -ad 1000 -as 128 -ar 300 -aa 0.1 -lr 4 -lw 0.05 -dt 0.5 -dc 0.25 -ds 0.5 -dp 64 -dr 0 -st 0.85"
# The Honeybee-like set with a lighter hemisphere, for office's 48 lamps.
HBL="-ab 2 -ad 250 -as 32 -ar 300 -aa 0.1 -lr 4 -lw 0.05 -dt 0.5 -dc 0.25 -ds 0.5 -dp 64 -dr 0 -st 0.85"
# case name | rtrace options | input (grid or view); each run well under
# two CPU minutes of the counting rtrace
cases() {
    echo "I0|-I -ab 0|pts"
    echo "I1|-I -ab 1|pts"
    if [ "$1" = office ]; then
        echo "I2|-I -ab 2 -ad 128 -as 32|pts"
        echo "hbl|-I $HBL|pts"
        echo "hbs|-I $HBL|first300.pts"     # small enough for make test
    elif [ "$1" = conference ]; then       # 77 lamps: lighter hemispheres as office
        echo "I2|-I -ab 2 -ad 256 -as 64|pts"
        echo "hbl|-I $HBL|pts"
        echo "hbs|-I $HBL|first88.pts"      # small enough for make test
        echo "hb|-I $HB|pts"                # the full set: 194 s (CPU_MAX=300 to time it)
    else
        echo "I2|-I -ab 2 -ad 512 -as 128|pts"
        echo "hb|-I $HB|pts"
    fi
    echo "v0|-ab 0|view.pts"
    echo "v1|-ab 1 -ad 256 -as 64|view.pts"
}

# the numbers of the RCOUNT line matching $1 ("name= N name= N ..."), tab-separated;
# $3 zeros when there is none (the counting build reports only after a first walk)
counts() {
    awk -v re="$1" -v n="$3" '$0 ~ re { s = ""; for (i = 2; i <= NF; i += 2) s = s (s == "" ? "" : "\t") $(i + 1); print s; f = 1 }
        END { if (!f) { s = "0"; for (i = 1; i < n; i++) s = s "\t0"; print s } }' "$2"
}

# Rows already in the table are kept (the script may be run in parts:
# SCENES="cmds terrain" test/ref/rtrace.sh counts).
run_counts() {
    [ -s $TSV ] || printf 'case\tscene\toptions\tinput\tcalls\tcells\tfullcells\ttests\tprimary\tshadow\tambient\tspecular\ttrans\tother\tcpu_seconds\n' > $TSV
    err=${TMPDIR:-/tmp}/rtrace-ref.$$
    for s in ${SCENES:-cmds terrain balls office $MODEL_SCENES}; do
        if is_model $s; then make_model_octree $s; fi
        cases $s | while IFS='|' read -r name opts input; do
            if awk -F'\t' -v n="$name" -v s="$s" '$1 == n && $2 == s { f = 1 } END { exit !f }' $TSV; then
                continue
            fi
            # one process (no -n), one ambient cache (no -af): what raycost traces;
            # the CPU time is the counting build's, a rough guide only
            /usr/bin/time -f '%U' -o $err.t "$RADCBIN/rtrace" -h $opts "$(octree $s)" \
                < $OUT/$s.$input > /dev/null 2> $err
            printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$s" "$opts" "$input" \
                "$(counts '^RCOUNT calls' $err 4)" "$(counts '^RCOUNT_KIND' $err 6)" "$(cat $err.t)" | tee -a $TSV
        done
    done
    rm -f $err $err.t
}

# The stock rtrace's CPU seconds for every row of the counts table (rows
# already timed are kept, as in run_counts).
CPUTSV=test/data/ref/rtrace-cpu.tsv
run_cpu() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtrace-cpu.XXXXXX")
    cc -O2 -std=c11 -o "$tmp/cputime" test/ref/cputime.c
    [ -s $CPUTSV ] || printf 'case\tscene\toptions\tinput\tstatus\tuser_s\tsys_s\tcpu_s\twall_s\tcommand\n' > $CPUTSV
    tail -n +2 $TSV | while IFS='	' read -r name s opts input calls rest; do
        case " ${SCENES:-$s} " in *" $s "*) ;; *) continue ;; esac
        if awk -F'\t' -v n="$name" -v s="$s" '$1 == n && $2 == s { f = 1 } END { exit !f }' $CPUTSV; then
            continue
        fi
        oct=octrees/$s.oct
        if is_model $s; then make_model_octree $s; oct=$s.oct; fi
        cmd="rtrace -h $opts $oct < rtrace/$s.$input"
        slow=$(awk -F'\t' -v n="$name" -v s="$s" -v max="${CPU_MAX:-120}" \
            '$1 == n && $2 == s { print ($15 > max) }' $TSV)
        if [ "$slow" = 1 ]; then
            printf '%s\t%s\t%s\t%s\tskipped\t-\t-\t-\t-\t%s\n' "$name" "$s" "$opts" "$input" "$cmd" | tee -a $CPUTSV
            continue
        fi
        best=
        for try in 1 2 3; do
            # opts is a word list on purpose
            # shellcheck disable=SC2086
            nice -n 19 "$tmp/cputime" "$tmp/t" "$RADBIN/rtrace" -h $opts "$(octree $s)" \
                < $OUT/$s.$input > /dev/null
            t=$(awk '{ printf "%.6f\t%.6f\t%.6f\t%.3f", $1, $2, $1 + $2, $3 }' "$tmp/t")
            cpu=$(echo "$t" | cut -f3)
            if [ -z "$best" ] || awk -v a="$cpu" -v b="$(echo "$best" | cut -f3)" 'BEGIN { exit !(a < b) }'; then
                best=$t
            fi
            # runs of 2 s and more: LONG_TRIES of them (the least kept): one run
            # on a shared machine read up to 25 % high (terrain I2 6.6 s, then 4.8 s)
            awk -v a="$cpu" -v t="$try" -v n="${LONG_TRIES:-2}" 'BEGIN { exit !(a >= 2 && t >= n) }' && break
        done
        printf '%s\t%s\t%s\t%s\tdone\t%s\t%s\n' "$name" "$s" "$opts" "$input" "$best" "$cmd" | tee -a $CPUTSV
    done
    rm -rf "$tmp"
}

# The built-in models' calibration runs, timed by raycost calibrate itself.
run_models() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtrace-models.XXXXXX")
    # MODEL_PASSES whole calibrations, each run's least CPU kept (as for the cpu table)
    pass=1
    while [ $pass -le "${MODEL_PASSES:-2}" ]; do
        nice -n 19 "${RAYCOST:-./raycost}" calibrate --rtrace "$RADBIN/rtrace" --json \
            -o "$tmp/calib.json" > "$tmp/pass$pass.json"
        pass=$((pass + 1))
    done
    python3 -c 'import glob, json, sys
best = {}
for f in sorted(glob.glob(sys.argv[1] + "/pass*.json")):
    for r in json.load(open(f))["runs"]:
        k = (r["model"], r["options"], r["input"])
        if k not in best:
            best[k] = r
        best[k]["cpu_seconds"] = min(best[k]["cpu_seconds"], r["cpu_seconds"])
print("model\toptions\tinput\tinput_rays\tcpu_s\tcommand")
for r in best.values():
    print("%s\t%s\t%s\t%d\t%.6f\trtrace -h %s %s.oct < %s.%s.pts" % (r["model"], r["options"],
          r["input"], r["input_rays"], r["cpu_seconds"], r["options"], r["model"], r["model"],
          r["input"]))' "$tmp" > test/data/ref/rtrace-cpu-models.tsv
    rm -rf "$tmp"
}

case $what in
grids) make_grids ;;
models) run_models ;;
counts) run_counts ;;
cpu) run_cpu ;;
conference) make_conference_grids; SCENES=conference run_counts; SCENES=conference run_cpu ;;
all) make_grids; run_counts; run_cpu; run_models ;;
*) echo "usage: rtrace.sh [grids|counts|cpu|models|conference|all]" >&2; exit 2 ;;
esac
