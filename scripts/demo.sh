#!/usr/bin/env bash
# make demo: the three jobs on the bundled sample meshes, results under reports/demo/:
#   audit     the bundled plan over each mesh (occlusion-aware coverage, heatmap, legs)
#   optimize  the same plan's altitudes: the finest mean GSD (best ground resolution of each
#             sample) that keeps a target coverage
#   plan      new waypoints that cover each mesh (greedy vantage sets), and the gaps of the
#             optimized plan filled back up to 99.5 %
#   tour      the fixed-wing tour through those waypoints (Dubins legs, rho = 40 m)
#   trajectory the multirotor trajectory through them (SOM + Bezier + LIO, clearance 5 m)
# then reports/demo/index.html, and scripts/paper.sh: the paper's scenes with every method of
# its Tables 1-3 and its fleets, reports/paper/index.html.
# Usage: scripts/demo.sh path/to/vantage
set -euo pipefail
bin=${1:-build/vantage}
cd "$(dirname "$0")/.."
out=reports/demo
mkdir -p "$out"
# Heights above the surface allowed for each mesh: the city plan flies 150-170 m above the
# ground and roofs, the mountain plan 400-680 m above the slopes.
declare -A zmax=([city_small]=180 [mountains_small]=700)
declare -A target=([city_small]=0.97 [mountains_small]=0.99)
declare -A shade=([city_small]=auto [mountains_small]=auto)  # relief under the heatmaps: the buildings, the slopes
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
echo "== the paper's comparisons (Tables 1-3, one vs two and three UAVs): scripts/paper.sh"
scripts/paper.sh "$bin" reports/paper
echo
"$bin" report "$out" --title "vantage demo: sample city and mountains"
echo "open $out/index.html (images and numbers of every step) and reports/paper/index.html (the paper's figures beside ours)"
