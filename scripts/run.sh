#!/usr/bin/env bash
# The main job: geodesic polar coordinates around a vertex of the Stanford bunny
# (from Debian's libcgal-demo), written to out/bunny_polar.tsv.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
meshes=$(bash "$root/scripts/fetch_meshes.sh")
mkdir -p "$root/out"
"$root/build/bin/dgpc" info "$meshes/bunny00.off"
"$root/build/bin/dgpc" polar "$meshes/bunny00.off" --vertex 0 --radius 0.04 --repeat 9 > "$root/out/bunny_polar.tsv"
echo "wrote $(wc -l < "$root/out/bunny_polar.tsv") lines (index, r, theta) to out/bunny_polar.tsv:"
head -n 5 "$root/out/bunny_polar.tsv"
