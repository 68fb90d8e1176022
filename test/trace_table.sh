#!/bin/sh
# trace_table.sh — the table of docs/trace.md: our `raycost trace` against
# Radiance's own rpict renders (fixtures/render-counts.txt), same view,
# 48x48, -ab 0/1, -ad 64, -lr 6.  Usage: test/trace_table.sh [raycost] [fixtures]
RC=${1:-./raycost}
FX=${2:-../shared/fixtures}
RC=$(cd "$(dirname "$RC")" && pwd)/$(basename "$RC")
FX=$(cd "$FX" && pwd)
echo "| octree | -ab | rays R / ours | cells/ray R / ours | tests/ray R / ours | non-primary cells/ray R* / ours | non-primary tests/ray R* / ours | ours shadow rays | -dt 0.05: rays | cells/ray | tests/ray |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for rc in "$FX/render-counts.txt" "$FX/meshes/render-counts.txt"; do
  dir=$(dirname "$rc")
  [ "$dir" = "$FX" ] && dir="$FX/octrees"
  tail -n +2 "$rc" | while read oct ab cpr tpr rays secs; do
    name=${oct%%.*}
    view=$(grep "^$name " "$FX/views.txt" | cut -d' ' -f2-)
    [ "$name" = meshes ] && view="-vp 14 -6 9 -vd -1 1 -0.7 -vu 0 0 1 -vh 50 -vv 40"
    [ -f "$dir/$oct" ] || continue
    sd="$FX/scenes"; [ "$name" = meshes ] && sd="$FX/meshes"
    js=$(cd "$sd" && "$RC" trace -q -w --json $view -x 48 -y 48 -ab "$ab" -ad 64 -lr 6 "$dir/$oct" 2>/dev/null) || { echo "| $oct | $ab | $rays | (failed) |"; continue; }
    jd=$(cd "$sd" && "$RC" trace -q -w --json $view -x 48 -y 48 -ab "$ab" -ad 64 -lr 6 -dt 0.05 "$dir/$oct" 2>/dev/null)
    printf '%s\n%s\n' "$js" "$jd" | python3 -c '
import json,sys
lines=sys.stdin.read().split("\n{")
j=json.loads(lines[0]); d=json.loads("{"+lines[1]); k=j["by_kind"]; p=k["primary"]
oct,ab,rays,cpr,tpr=sys.argv[1:6]
rays=int(rays); cpr=float(cpr); tpr=float(tpr)
def np(tot,n,pt,pn):
    return (tot-pt)/(n-pn) if n>pn else float("nan")
rc=np(cpr*rays,rays,p["cells"],p["rays"]); rt=np(tpr*rays,rays,p["tests"],p["rays"])
oc=np(j["cells"],j["rays"],p["cells"],p["rays"]); ot=np(j["tests"],j["rays"],p["tests"],p["rays"])
print("| %s | %s | %d / %d | %.2f / %.2f | %.2f / %.2f | %.2f / %.2f | %.2f / %.2f | %d %% | %d | %.2f | %.2f |" % (oct,ab,rays,j["rays"],cpr,j["cells_per_ray"],tpr,j["tests_per_ray"],
  rc,oc,rt,ot,round(100.0*k["shadow"]["rays"]/max(1,j["rays"])),d["rays"],d["cells_per_ray"],d["tests_per_ray"]))
' "$oct" "$ab" "$rays" "$cpr" "$tpr"
  done
done
