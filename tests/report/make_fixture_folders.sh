#!/usr/bin/env bash
# The report tests' folders (a ctest fixture): a two-cell sweep of about a
# second a cell, whose cells' run folders are the runs the tests report on,
# and the comparison page of those two runs.
# usage: make_fixture_folders.sh AOM_BINARY OUT
set -euo pipefail
aom=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
"$aom" sweep "$here/two_cells.yaml" --jobs 2 --out "$out/sweep" > "$out/sweep.log" 2>&1 ||
  { cat "$out/sweep.log"; exit 1; }
"$aom" compare "$out/sweep/cells/default__milk_box_blue__s3/run" "$out/sweep/cells/default__cereal_box__s3/run" \
  --out "$out/compare.html" > "$out/compare.log" 2>&1 || { cat "$out/compare.log"; exit 1; }
echo "fixture folders in $out"
