#!/bin/sh
# gen.sh — remake test/data/gen/*.rad, the outputs of Radiance's gensurf,
# genrev and genworm for every line of test/data/gen/CASES ("name: command").
# usage: RADBIN=/path/to/radiance/bin test/ref/gen.sh
# The commands run in test/data/gen with RAYPATH=. (for their -f files).
# The stock build this was made with: LBNL-ETA/Radiance master bcffc2b5,
# built by ../shared/tools/build-radiance.sh (cmake Release: -O3 -mavx2 -mfma).
set -eu
: "${RADBIN:?set RADBIN to the directory of Radiance's binaries}"
dir=$(cd "$(dirname "$0")/../data/gen" && pwd)
cd "$dir"
export RAYPATH=.
PATH=$RADBIN:$PATH
while IFS= read -r line; do
    case $line in ''|'#'*) continue ;; esac
    name=${line%%: *}
    cmd=${line#*: }
    eval "$cmd" > "$name.rad"
done < CASES
echo "remade $(grep -c ': ' CASES) outputs in $dir"
