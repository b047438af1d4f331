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
#   trajectory the multirotor trajectory through them (SOM + Bezier + LIO, clearance 5 m), and
#             the paper's Sec. 3.3 comparison: every method on its 20 x 20 m scene with three
#             prisms (art-gallery waypoints, Table 4 limits)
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
  echo "== $name: the multirotor trajectory through the planned waypoints (10 m/s, clearance 5 m)"
  "$bin" plan trajectory --mesh "$mesh" --waypoints "$d/3-plan/waypoints.csv" --out "$d/6-trajectory"
  echo
done
paper="$out/paper_area"
mkdir -p "$paper"
echo '{"type":"Polygon","coordinates":[[[0,0],[700,0],[700,900],[0,900],[0,0]]]}' >"$paper/area.geojson"
echo "== the paper's 700 x 900 m area: lattice waypoints at 120 m, then every tour method (Table 1)"
"$bin" plan waypoints --area "$paper/area.geojson" --method lattice --altitude 120 --out "$paper/1-lattice"
"$bin" plan tour --area "$paper/area.geojson" --waypoints "$paper/1-lattice/waypoints.csv" --turn-radius 50 --speed 20 \
  --compare --out "$paper/2-tour"
scene="$out/paper_scene"
mkdir -p "$scene"
echo '{"type":"Polygon","coordinates":[[[0,0],[20,0],[20,20],[0,20],[0,0]]]}' >"$scene/area.geojson"
echo '{"type":"FeatureCollection","features":[
 {"type":"Feature","properties":{"height":4},"geometry":{"type":"Polygon","coordinates":[[[3,3],[8,4],[5,8],[3,3]]]}},
 {"type":"Feature","properties":{"height":6},"geometry":{"type":"Polygon","coordinates":[[[12,3],[17,4],[16,9],[11,8],[12,3]]]}},
 {"type":"Feature","properties":{"height":3},"geometry":{"type":"Polygon","coordinates":[[[4,12],[9,11],[10,16],[5,17],[4,12]]]}}]}' \
  >"$scene/obstacles.geojson"
site=(--area "$scene/area.geojson" --obstacles "$scene/obstacles.geojson" --resolution 0.25)
echo "== the paper's 20 x 20 m scene (Sec. 3.3): art-gallery waypoints, then every trajectory method (Tables 2-3)"
"$bin" plan waypoints "${site[@]}" --method art-gallery --out "$scene/1-art-gallery"
"$bin" plan trajectory "${site[@]}" --waypoints "$scene/1-art-gallery/waypoints.csv" --paper-limits --clearance 1 \
  --compare --out "$scene/2-trajectory"
echo
"$bin" report "$out" --title "vantage demo: sample city and mountains"
echo "open $out/index.html (images and numbers of every step)"
