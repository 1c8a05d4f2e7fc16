#!/usr/bin/env bash
# The report tests' folders (a ctest fixture): a two-cell sweep of about a
# second a cell, whose cells' run folders are the runs the tests report on,
# the comparison page of those two runs, and a run of two loops (two_loops/).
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
# A run of two whole loops (the sweep's camera and voxels, max_loops 2; about 10 s), whose page
# colours by loop.
"$aom" run "$here/../../configs/default.yaml" --out "$out/two_loops" --set features.plugin=orb \
  --set camera.width=320 --set camera.height=240 --set camera.fx=262.5 --set camera.fy=262.5 \
  --set camera.cx=159.5 --set camera.cy=119.5 --set pipeline.max_loops=2 --set pipeline.map_voxel=0.006 \
  --set pipeline.model_voxel=0.006 \
  --set pipeline.model_smoothing_radius=0 --set world.timestep=0.004 --set mesher.plugin=cgal_advancing_front \
  > "$out/two_loops.log" 2>&1 || { cat "$out/two_loops.log"; exit 1; }
echo "fixture folders in $out"
