#!/bin/sh
# runone.sh — one rpict run, timed, as a tab-separated line on stdout.
#
#   runone.sh RPICT DIR OCTREE RES "VIEW" "OPTIONS" CPU_LIMIT
#
# Runs `RPICT VIEW -x RES -y RES OPTIONS OCTREE` (RES may be WxH) in DIR under nice -n 19,
# with a CPU-seconds ceiling (ulimit -t) so that a bad estimate cannot
# hog the shared machine.  Prints
#
#   status xres yres user_s sys_s wall_s calls cells fullcells tests
#          primary shadow ambient specular trans other
#
# status is "done" or "killed"; the count fields are "-" when the rpict
# is a stock one (it prints no RCOUNT lines) or when the run was killed.
# The CPU seconds are the child's rusage, from the cputime wrapper
# ($CPUTIME, built from cputime.c by make-ref.sh).

rpict=$1 dir=$2 oct=$3 res=$4 view=$5 opts=$6 limit=$7
# RES is N (-x N -y N) or WxH (-x W -y H).
case $res in *x*) xr=${res%x*} yr=${res#*x} ;; *) xr=$res yr=$res ;; esac
tmp=$(mktemp -d "${TMPDIR:-/tmp}/runone.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

# View and options are word lists on purpose: they are split here.
# shellcheck disable=SC2086
(cd "$dir" && ulimit -t "$limit" &&
 exec nice -n 19 "$CPUTIME" "$tmp/time" "$rpict" $view -x "$xr" -y "$yr" $opts "$oct") \
      >"$tmp/pic" 2>"$tmp/err"
rc=$?

# The resolution line ends the picture's header: "-Y 102 +X 128".
resline=$(head -c 65536 "$tmp/pic" | tr -d '\000' | grep -a -m1 -E '^[-+]Y +[0-9]+ +[-+]X +[0-9]+')
status=done
[ "$rc" -eq 0 ] && [ -n "$resline" ] || status=killed

awk -v status="$status" -v resline="$resline" '
    # Each RCOUNT line is "RCOUNT name= value name= value ...".
    /^RCOUNT/ { for (i = 2; i < NF; i += 2) { k = $i; sub(/=$/, "", k); v[k] = $(i + 1) } }
    END {
        n = split(resline, r, / +/)
        yres = (n >= 4) ? r[2] : "-"; xres = (n >= 4) ? r[4] : "-"
        if (status != "done") { xres = "-"; yres = "-" }
        getline t < TIMEFILE
        split(t, tt, / /)
        u = (tt[1] != "") ? tt[1] : "-"; s = (tt[2] != "") ? tt[2] : "-"
        w = (tt[3] != "") ? tt[3] : "-"
        line = status "\t" xres "\t" yres "\t" u "\t" s "\t" w
        m = split("calls cells fullcells tests primary shadow ambient specular trans other", f, " ")
        for (i = 1; i <= m; i++)
            line = line "\t" ((status == "done" && (f[i] in v)) ? v[f[i]] : "-")
        print line
    }' TIMEFILE="$tmp/time" "$tmp/err"
