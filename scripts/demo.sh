#!/usr/bin/env bash
# make demo: audit the bundled plans over the bundled sample meshes and write the results
# under reports/demo/. Usage: scripts/demo.sh path/to/vantage
set -euo pipefail
bin=${1:-build/vantage}
cd "$(dirname "$0")/.."
out=reports/demo
mkdir -p "$out"
for name in city_small mountains_small; do
  echo "== $name: audit of meshes/$name.waypoints.csv"
  "$bin" audit --mesh "meshes/$name.obj" --waypoints "meshes/$name.waypoints.csv" --out "$out/$name/audit" --samples-csv
done
echo
"$bin" report "$out" --title "vantage demo: sample city and mountains"
echo "open $out/index.html (images and numbers of every step)"
