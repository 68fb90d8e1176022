#!/bin/sh
# valgrind.sh RAYCOST — run the CLI under valgrind on a representative set
# of commands (check, oconv, getinfo, estimate, rays, trace, xform, genbox,
# obj2mesh, and a few failing inputs).  Fails on any memory error or leak.
# Fixtures from test/data, else ../shared/fixtures (as the suite finds them).
set -u
rc=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
root=$(cd "$(dirname "$0")/.." && pwd)
F=$root/test/data
[ -f "$F/scenes/prims.rad" ] || F=$root/../shared/fixtures
[ -f "$F/scenes/prims.rad" ] || { echo "valgrind.sh: no fixtures"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
VG="valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=definite,indirect,possible --errors-for-leak-kinds=definite,indirect,possible"
fails=0; n=0

# run WANT cmd...: WANT = "ok" (exit 0) or "fail" (exit 1 or 2, a bad input)
run() {
    want=$1; shift
    n=$((n + 1))
    (cd "$F/scenes" && $VG "$rc" "$@") >"$tmp/out" 2>"$tmp/err" <"${STDIN:-/dev/null}"
    st=$?
    if [ $st -eq 99 ] || grep -q '^==[0-9]*==' "$tmp/err"; then
        echo "VALGRIND: raycost $*"; grep '^==' "$tmp/err" | head -30; fails=$((fails + 1))
    elif [ "$want" = ok ] && [ $st -ne 0 ]; then
        echo "FAILED ($st): raycost $*"; head -5 "$tmp/err"; fails=$((fails + 1))
    elif [ "$want" = fail ] && { [ $st -eq 0 ] || [ $st -ge 128 ]; }; then
        echo "NOT REFUSED ($st): raycost $*"; fails=$((fails + 1))
    fi
}

sed -n 2,201p "$F/rays/prims.random.ref" | awk '{print $1,$2,$3,$4,$5,$6}' > "$tmp/prims.rays"
sed -n 2,201p "$F/rays/inst.random.ref" | awk '{print $1,$2,$3,$4,$5,$6}' > "$tmp/inst.rays"
printf 'void plastic m 0 0 5 1 1 1 0 0\nm sphere s 0 0 4 0 0 0 1\nm polygon p 0 0 9 1 2 3\n' > "$tmp/bad.rad"
printf '0 0 10 0 0 -1\n1 2 x\n' > "$tmp/bad.rays"

run ok check prims.rad
run ok check --json cmds.rad
run ok oconv prims.rad
run ok oconv -f -n 2 chair.rad
run ok oconv inst.rad
run ok getinfo -d "$F/octrees/prims.oct"
run ok estimate prims.rad
run ok estimate --json "$F/octrees/inst.oct"
STDIN=$tmp/prims.rays run ok rays -on "$F/octrees/prims.oct"
STDIN=$tmp/inst.rays run ok rays -t 2 "$F/octrees/inst.oct"
run ok trace -q -x 12 -y 12 -vp 8 -7 4 -vd -1 1 -0.45 -o "$tmp/p.hdr" "$F/octrees/prims.oct"
run ok trace -q -x 8 -y 8 -ab 1 -ad 4 -t 2 -vp 1.5 -1.2 1.2 -vd -1 0.8 -0.5 "$F/octrees/chair.oct"
run ok xform -rz 30 -t 1 2 3 chair.rad
run ok xform cmds.rad
run ok genbox m box 1 2 3 -r .1
run ok obj2mesh "$F/meshes/cab.obj" "$tmp/cab.rtm"
run ok -M 1G oconv prims.rad
# failures must be clean too
run fail oconv "$tmp/bad.rad"
run fail oconv /dev/zero
run fail -M 4k estimate prims.rad
STDIN=$tmp/bad.rays run fail rays "$F/octrees/prims.oct"
run fail trace -q -vd 0 0 0 "$F/octrees/prims.oct"
run fail xform -a 100000000 -t 1 0 0 chair.rad

echo "valgrind: $n commands, $fails failed"
[ $fails -eq 0 ]
