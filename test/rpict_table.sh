#!/bin/sh
# rpict_table.sh — docs/rpict-table.md: every row of the counting rpict's
# reference tables against `raycost trace ... --json` on the same command:
# test/data/rpict-counts.tsv (fixture scenes at 128, set c at 64) and,
# when present, $REF/rpict-counts-fixtures.tsv (fixtures at 256 and the
# probes) and $REF/rpict-counts-models.tsv (the built-in models at 128 and
# 256), REF defaulting to test/data/ref.  A row passes at +-10 % rays and
# +-5 % cells and tests per ray.  Rows whose rpict run traced more than
# BUDGET rays (default 3 million) are listed as skipped; misses up to SEEDS
# rays (default 1 million) are rerun with our seeds 2-8 to show our spread.
#
# Usage: test/rpict_table.sh [raycost] [fixtures] > docs/rpict-table.md
# (make rpict-table).  Needs only the shell, awk and sha256sum.
RC=${1:-./raycost}
FX=${2:-../shared/fixtures}
REF=${REF:-test/data/ref}
BUDGET=${BUDGET:-3000000}
SEEDS=${SEEDS:-1000000}     # misses up to this many rays are rerun with seeds 2-8
RC=$(cd "$(dirname "$RC")" && pwd)/$(basename "$RC")
FX=$(cd "$FX" && pwd)
[ -d "$REF" ] && REF=$(cd "$REF" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

set_options() {
    case $1 in
    a) echo "-ab 0" ;;
    b) echo "-ab 1" ;;
    c) echo "-ab 2 -aa .15 -ar 128 -ad 1024 -as 256" ;;
    d) echo "-ab 1 -aa 0 -ad 64 -as 0 -ps 1" ;;
    e) echo "-ab 0 -ps 1 -dt 0 -ds 0 -dr 0" ;;
    esac
}

# One number of our JSON: key [kind].
json() {
    if [ -n "$2" ]; then
        sed -n "s/.*\"$2\": {\"rays\": \([0-9]*\).*/\1/p" "$1"
    else
        sed -n "s/.*\"$2$3\": \([0-9.]*\).*/\1/p" "$1" | head -1
    fi
}

# A built-in model's scene and octree in $tmp, once; 1 if its text is not
# the one the reference table was made from.
model_octree() {
    [ -f "$tmp/$1.oct" ] && return "$(cat "$tmp/$1.ok")"
    "$RC" model "$1" -o "$tmp/$1.rad" || return 1
    (cd "$tmp" && "$RC" oconv -f "$1.rad" > "$1.oct") || return 1
    want=$(awk -v m="$1" '$1 == m { print $2 }' "$REF/models.tsv")
    have=$(sha256sum "$tmp/$1.rad" | cut -d' ' -f1)
    if [ "$want" = "$have" ]; then echo 0 > "$tmp/$1.ok"; else echo 1 > "$tmp/$1.ok"; fi
    return "$(cat "$tmp/$1.ok")"
}

# Rows "origin scene set res calls cells tests primary shadow ambient specular trans".
rows() {
    tail -n +2 test/data/rpict-counts.tsv | awk '{ print "fixture", $1, $2, $3, $4, $5, $7, $8, $9, $10, $11, $12 }'
    for f in fixtures models; do
        [ -f "$REF/rpict-counts-$f.tsv" ] || continue
        o=${f%s}
        tail -n +2 "$REF/rpict-counts-$f.tsv" | awk -v o="$o" '
            o == "fixture" && $3 == 128 || o == "fixture" && $2 == "c" && $3 == 64 { next }
            { print o, $1, $2, $3, $4, $5, $7, $8, $9, $10, $11, $12 }'
    done
}

# Our run of one row into $tmp/out.json (extra options in $5); prints a
# status word.
run_row() {
    origin=$1 scene=$2 set=$3 res=$4
    opts="$(set_options "$set") $5"
    if [ "$origin" = fixture ]; then
        view=$(grep "^$scene " "$FX/views.txt" | cut -d' ' -f2-)
        dir=$FX/scenes
        oct=$FX/octrees/$scene.oct
    else
        model_octree "$scene" || { echo changed; return; }
        view=$("$RC" model "$scene" --view)
        dir=$tmp
        oct=$tmp/$scene.oct
    fi
    # RES is N (-x N -y N) or WxH
    case $res in *x*) xr=${res%x*} yr=${res#*x} ;; *) xr=$res yr=$res ;; esac
    # shellcheck disable=SC2086
    (cd "$dir" && nice -n 19 "$RC" trace $view -x "$xr" -y "$yr" $opts "$oct" -q --json) \
        > "$tmp/out.json" 2>/dev/null && echo ran || echo failed
}

# One table line: rpict's numbers, ours, the ratios and the verdict.
row_line() {
    echo "$*" | awk '
    function pct(a, b) { return b > 0 ? sprintf("%+.1f %%", 100 * (a / b - 1)) : "–" }
    {
        name = $1; set = $2; res = $3
        rr = $4; rc = $5 / $4; rt = $6 / $4
        orays = $12; oc = $13 / $12; ot = $14 / $12
        dr = orays / rr - 1; dc = oc / rc - 1; dt = ot / rt - 1
        ok = (dr <= 0.10 && dr >= -0.10 && dc <= 0.05 && dc >= -0.05 && dt <= 0.05 && dt >= -0.05)
        split("primary shadow ambient specular trans", kn, " ")
        ks = ""
        for (i = 1; i <= 5; i++) {
            r = $(6 + i); o = $(14 + i)
            if (r + o > 0.05 * rr && (r == 0 || o / r > 1.1 || o / r < 0.9))
                ks = ks sprintf("%s%s %s", ks == "" ? "" : ", ", kn[i], r ? pct(o, r) : "(none in rpict)")
        }
        printf "| %s | %s | %s | %d | %d | %s | %.3f / %.3f | %s | %.3f / %.3f | %s | %s | %s |\n",
            name, set, res, rr, orays, pct(orays, rr), rc, oc, pct(oc, rc), rt, ot, pct(ot, rt),
            ok ? "pass" : "**miss**", ks
        print (ok ? "pass" : "miss") > "/dev/stderr"
    }'
}

# Why a row misses, from what was found out about it (kept here, beside
# the table it explains).
why() {
    tubes="a few primary samples decide this row: a rough-steel reflection that slips \
into the open bottom of the chair's post tube bounces there up to -lr times, with an \
ambient hemisphere at each bounce, so rpict's own count moves by up to 2x when only -pj \
changes (test/ref/rpict-jitter.tsv: rpict at 16 -pj values; over the same values our \
mean is +3.7 % of rpict's for set b at 128 and -2.6 % for set c at 64)."
    case "$1 $2 $3 $4" in
    "fixture chair b "*|"fixture chair c "*|"fixture inst b "*|"fixture inst c "*)
        echo "$tubes" ;;
    "fixture cmds c 64"|"fixture cmds c 256")
        echo "rpict's own variance: a few primary samples meet cmds' thin objects and make" \
             "its ambient records (rpict: 41 at 64, 270 at 256), so one render's count moves" \
             "by tens of percent: at 8 -pj values (.52-.78) rpict traces 171542 to 186907" \
             "rays at 256 (mean 180228; our mean over seeds 1-8 is +3.0 %), and at 16 -pj" \
             "values at 64 its mean is 26561 with ours at the same -pj values +5.1 %" \
             "(test/ref/rpict-jitter.tsv, judged so by t_rpict)." ;;
    "fixture cmds c 32")
        echo "at 32x23 nearly all of the 102 primary samples miss the scene, and whether one" \
             "meets the thin objects in view decides whether any ambient hemisphere is made:" \
             "our seed 1 meets none (rpict at -pj .55 traces 7547 rays, at .60 1126)." ;;
    "model teapot c 32")
        echo "rpict's own variance: over 8 -pj values (.55-.75) rpict traces 2.05 to 2.36" \
             "M rays with 10.09 to 10.67 tests per ray (mean 2.20 M, 10.40); over our seeds" \
             "1-8 we trace 2.04 to 2.35 M with 9.87 to 10.61 (mean 2.21 M, 10.31: +0.5 %" \
             "rays, -0.9 % tests per ray). The shadow rays, which set the tests per ray," \
             "are those of the second bounce's hits: every sample of the two lamps is" \
             "tested there (no ambient value yet), so they follow where the -ab 2 records" \
             "sit (teapot or floor)." ;;
    *)
        echo "not yet investigated." ;;
    esac
}

cat <<'EOF'
# rpict's rays against raycost's ray policy

Made by `make rpict-table` (test/rpict_table.sh): every row of the counting rpict's
reference tables (test/data/rpict-counts.tsv, the fixture scenes at 128 and set c at 64;
test/data/ref/rpict-counts-*.tsv, the fixtures at 256 and the built-in models at 128 and
256, with the set c probes at 32 and 64) run through `raycost trace` with the same view,
resolution and options. rpict's defaults otherwise; our seed 1. Option sets: a `-ab 0`;
b `-ab 1`; c `-ab 2 -aa .15 -ar 128 -ad 1024 -as 256`; d `-ab 1 -aa 0 -ad 64 -as 0 -ps 1`;
e `-ab 0 -ps 1 -dt 0 -ds 0 -dr 0`.

A row passes with rays within ±10 % of rpict's and cells and tests per ray within ±5 %.
"kinds off" lists the ray kinds (as the counting rpict sorts them) that hold over 5 % of
the rays and differ by more than 10 %. Why each miss misses is below the table.
EOF
echo "Rows whose rpict run traced more than $BUDGET rays are skipped (BUDGET=N make rpict-table;"
echo "3 million unless told)."
cat <<'EOF'

| scene | set | res | rpict rays | our rays | rays | cells/ray R / ours | cells/ray | tests/ray R / ours | tests/ray | verdict | kinds off |
|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|
EOF
: > "$tmp/verdicts"
: > "$tmp/misses"
rows | while read -r origin scene set res calls cells tests pri sha amb spe tra; do
    name=$scene; [ "$origin" = model ] && name="$scene (model)"
    if [ "$calls" -gt "$BUDGET" ]; then
        echo "| $name | $set | $res | $calls | – | – | | | | | skipped (over the budget) | |"
        echo skipped >> "$tmp/verdicts"
        continue
    fi
    st=$(run_row "$origin" "$scene" "$set" "$res")
    if [ "$st" != ran ]; then
        echo "| $name | $set | $res | $calls | – | – | | | | | $st | |"
        echo "$st" >> "$tmp/verdicts"
        continue
    fi
    j=$tmp/out.json
    ours="$(json "$j" "" rays) $(json "$j" "" cells) $(json "$j" "" tests)"
    ours="$ours $(json "$j" primary) $(json "$j" shadow) $(json "$j" diffuse) $(json "$j" specular) $(json "$j" transmitted)"
    v=$(row_line "$(echo "$name" | tr ' ' '_')" "$set" "$res" "$calls" "$cells" "$tests" \
        "$pri" "$sha" "$amb" "$spe" "$tra" $ours 2>&1 >"$tmp/line")
    sed 's/_(model)/ (model)/' "$tmp/line"
    echo "$v" >> "$tmp/verdicts"
    [ "$v" = miss ] || continue
    spread=""
    if [ "$calls" -le "$SEEDS" ]; then
        lo=$(json "$j" "" rays) hi=$lo
        for s in 2 3 4 5 6 7 8; do
            [ "$(run_row "$origin" "$scene" "$set" "$res" "-s $s")" = ran ] || continue
            n=$(json "$j" "" rays)
            [ "$n" -lt "$lo" ] && lo=$n
            [ "$n" -gt "$hi" ] && hi=$n
        done
        spread="$lo $hi"
    fi
    echo "$origin $scene $set $res $calls $spread" >> "$tmp/misses"
done
echo
awk '{ n[$1]++ } END { printf "Rows: %d passed, %d missed, %d skipped", n["pass"], n["miss"], n["skipped"];
      if (n["changed"]) printf ", %d not run (model text changed since the table)", n["changed"];
      if (n["failed"]) printf ", %d failed", n["failed"]; print "." }' "$tmp/verdicts"
echo
echo "## Why the misses miss"
echo
if [ -s "$tmp/misses" ]; then
    while read -r origin scene set res calls lo hi; do
        seeds=""
        if [ -n "$hi" ]; then
            if [ "$calls" -ge "$lo" ] && [ "$calls" -le "$hi" ]; then
                seeds=" Over our seeds 1-8 we trace $lo to $hi rays: rpict's $calls is inside that spread."
            else
                seeds=" Over our seeds 1-8 we trace $lo to $hi rays: rpict's $calls is outside that spread."
            fi
        fi
        printf -- '- %s %s set %s at %s: %s%s\n' "$origin" "$scene" "$set" "$res" \
            "$(why "$origin" "$scene" "$set" "$res")" "$seeds"
    done < "$tmp/misses"
else
    echo "None."
fi
