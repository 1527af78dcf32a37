#!/usr/bin/env bash
# The main job: in background Blender, stamp a decal image onto a subdivided
# Suzanne, save out/demo.blend and render out/demo.png with Cycles (plus the
# distortion view, out/demo_distortion.png).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
mkdir -p "$root/out"
blender -b --factory-startup --python-exit-code 1 --python "$root/blender_scripts/demo.py" -- "$root/out" \
  > "$root/out/demo.log" 2>&1 || { tail -n 30 "$root/out/demo.log"; exit 1; }
grep '^demo:' "$root/out/demo.log"
