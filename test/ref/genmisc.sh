#!/bin/sh
# Remake test/data/gen/*.rad for the cases of test/data/gen/CASES.misc with
# Radiance's own genprism and gensky.  RADBIN names the directory of the
# stock Radiance binaries (built from LBNL-ETA/Radiance master bcffc2b).
# Each case runs in test/data/gen; only its standard output is kept.
set -e
: "${RADBIN:?set RADBIN to the directory of the Radiance binaries}"
cd "$(dirname "$0")/../data/gen"
grep -v '^#' CASES.misc | while IFS= read -r line; do
    name=${line%%: *}
    cmd=${line#*: }
    PATH="$RADBIN:$PATH" sh -c "$cmd" > "$name.rad" 2>/dev/null || true
    echo "$name: $(wc -c < "$name.rad") bytes"
done
