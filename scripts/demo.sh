#!/usr/bin/env bash
# make demo: the three jobs on the bundled sample meshes, results under reports/demo/:
#   audit     the bundled plan over each mesh (occlusion-aware coverage, heatmap, legs)
#   optimize  the same plan's altitudes: the finest mean GSD (best ground resolution of each
#             sample) that keeps a target coverage
#   plan      new waypoints that cover each mesh (greedy vantage sets), and the gaps of the
#             optimized plan filled back up to 99.5 %
#   tour      the fixed-wing tour through those waypoints (Dubins legs, rho = 40 m), and the
#             paper's Table 1 comparison: every tour method on its 700 x 900 m area (lattice at
#             120 m, 90 degree cone, rho = 50 m)
# then reports/demo/index.html. Usage: scripts/demo.sh path/to/vantage
set -euo pipefail
bin=${1:-build/vantage}
cd "$(dirname "$0")/.."
out=reports/demo
mkdir -p "$out"
# Heights above the surface allowed for each mesh: the city plan flies 150-170 m above the
# ground and roofs, the mountain plan 400-680 m above the slopes.
declare -A zmax=([city_small]=180 [mountains_small]=700)
declare -A target=([city_small]=0.97 [mountains_small]=0.99)
declare -A shade=([city_small]=off [mountains_small]=on)  # relief under the terrain's heatmaps
for name in city_small mountains_small; do
  mesh="meshes/$name.obj" plan="meshes/$name.waypoints.csv" d="$out/$name"
  echo "== $name: audit of $plan"
  "$bin" audit --mesh "$mesh" --waypoints "$plan" --out "$d/1-audit" --samples-csv --hillshade "${shade[$name]}"
  echo "== $name: optimize the altitudes of $plan to ${target[$name]} coverage at the finest mean GSD"
  "$bin" optimize --mesh "$mesh" --waypoints "$plan" --out "$d/2-optimize" --zmax "${zmax[$name]}" \
    --hillshade "${shade[$name]}" \
    --target-coverage "${target[$name]}"
  echo "== $name: plan waypoints that cover the mesh (greedy vantage sets)"
  "$bin" plan waypoints --mesh "$mesh" --method greedy --zmax "${zmax[$name]}" --out "$d/3-plan"
  echo "== $name: fill the gaps of the optimized plan up to 99.5 %"
  "$bin" plan fill-gaps --mesh "$mesh" --waypoints "$d/2-optimize/optimized.csv" --zmax "${zmax[$name]}" --target-coverage 0.995 \
    --out "$d/4-fill-gaps"
  echo "== $name: the fixed-wing tour through the planned waypoints (turn radius 40 m, 18 m/s)"
  "$bin" plan tour --mesh "$mesh" --waypoints "$d/3-plan/waypoints.csv" --turn-radius 40 --speed 18 --out "$d/5-tour"
  echo
done
paper="$out/paper_area"
mkdir -p "$paper"
echo '{"type":"Polygon","coordinates":[[[0,0],[700,0],[700,900],[0,900],[0,0]]]}' >"$paper/area.geojson"
echo "== the paper's 700 x 900 m area: lattice waypoints at 120 m, then every tour method (Table 1)"
"$bin" plan waypoints --area "$paper/area.geojson" --method lattice --altitude 120 --out "$paper/1-lattice"
"$bin" plan tour --area "$paper/area.geojson" --waypoints "$paper/1-lattice/waypoints.csv" --turn-radius 50 --speed 20 \
  --compare --out "$paper/2-tour"
echo
"$bin" report "$out" --title "vantage demo: sample city and mountains"
echo "open $out/index.html (images and numbers of every step)"
