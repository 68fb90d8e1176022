#!/bin/sh
# bench.sh — speed figures (make bench).  Never part of the tests.
# Usage: test/bench.sh path/to/raycost
# Each section prints figures; nothing here fails the build.
RAYCOST=${1:-./raycost}
case $RAYCOST in /*) ;; *) RAYCOST=$(pwd)/$RAYCOST ;; esac
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SHARED=$ROOT/../shared/fixtures
[ -d "$SHARED" ] || SHARED=$ROOT/test/data
export RAYCOST ROOT SHARED
for part in "$ROOT"/test/bench.d/*.sh; do
    [ -f "$part" ] || continue
    echo "== $(basename "$part" .sh)"
    sh "$part"
done
